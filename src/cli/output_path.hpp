// What `attitude shot -o` names (docs/cli.md): a PNG file, a numbered
// sequence of them (a printf-style %d in the name, or the number put before
// the extension), one video or animated image of every frame (.mp4, .webm,
// .gif, .apng: media/animation.hpp), or "-", standard output. Checked before anything renders,
// so that a wrong name costs nothing and nothing at the path is touched.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "core/result.hpp"
#include "media/animation.hpp"

namespace attitude::cli {

struct OutputTarget {
    std::string typed;                              // as given to -o
    bool standard_output = false;                   // "-": one PNG to standard output
    bool numbered = false;                          // `typed` holds a %d, %Nd or %0Nd
    std::optional<media::AnimationKind> animation;  // one file holding every frame
};

// The image types attitude writes, by extension: .png, then the animated ones.
const std::vector<std::string>& output_extensions();

// Refuses an unknown or missing extension (listing the known ones), a
// pattern with other than one %d-style number (%% is a literal %), and an
// empty name, a frame number in an animated file's name. Messages start
// with "-o TYPED: ".
Result<OutputTarget> parse_output(const std::string& typed);

// Frame `index` of `count`: the pattern's number, else for a PNG sequence
// the name with -NNNN before the extension, else (one PNG, an animated file)
// the name itself.
std::string output_file(const OutputTarget& target, std::size_t index, std::size_t count);

// Every file a `count`-frame shot would write is a new name or a regular
// file (core/atomic_file.hpp: check_output_target), and standard output is
// one image that does not go to a terminal; an animated file has at least
// two frames.
Result<bool> check_output(const OutputTarget& target, std::size_t count, bool stdout_is_terminal);

}  // namespace attitude::cli
