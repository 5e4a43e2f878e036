// Animated output: a shot's frames as one video or animated image, encoded
// in process by Debian's FFmpeg libraries (libavcodec, libavformat,
// libswscale, and libavfilter's palette filters for GIF), never by running a
// program. The kind follows the file's extension:
//
//   .mp4   H.264 (libx264), yuv420p, BT.709 limited range, the index (moov)
//          at the front so that slide software and browsers start at once;
//          no transparency; an odd width or height is made even by repeating
//          the last column or row (yuv420p halves the chroma)
//   .webm  VP9 (libvpx), yuv420p, or yuva420p for a transparent image
//   .gif   one 256-colour palette made from the whole clip (palettegen),
//          dithered (paletteuse, sierra2_4a, redithered only where a frame
//          changed, so still parts do not crawl); a transparent image keeps
//          binary transparency (alpha below 128 is clear); loops forever
//   .apng  lossless RGBA (or RGB when opaque) frames; loops forever
//
// The file is written the way every file attitude makes is
// (core/atomic_file.hpp): to PATH.tmp-PID created new beside PATH, renamed
// onto PATH by finish(); a writer destroyed before finish() removes its
// temporary file and leaves PATH as it was.
//
// The encoders live in a module of their own, attitude-media.so
// (media/ffmpeg_writer.cpp), opened with dlopen by open_animation() the
// first time a clip is written: FFmpeg's libraries bring over a hundred
// shared objects (the Vulkan loader among them), which no other command
// should load or need installed.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/result.hpp"
#include "render/image.hpp"

namespace attitude::media {

enum class AnimationKind { Mp4, WebM, Gif, Apng };

// The extensions above, lowercase with the dot, in that order.
const std::vector<std::string>& animation_extensions();
// The kind an extension (any case, with the dot) names, if any.
std::optional<AnimationKind> animation_kind(const std::string& extension);
const char* extension_of(AnimationKind kind);

struct AnimationSettings {
    AnimationKind kind = AnimationKind::Mp4;
    int width = 0, height = 0;  // every frame's size
    double fps = 30;            // (0, 240]
    bool transparent = false;   // frames carry alpha that matters (refused for .mp4)
    std::string software;  // the container's "encoder"/comment metadata, when it has such a field
};

// Why `settings` cannot be written, or true: a size (at least 2x2, at most
// 8192x8192), an fps, and transparency only where the kind keeps it. The
// messages say what to do instead.
Result<bool> check_settings(const AnimationSettings& settings);

class AnimationWriter {
  public:
    virtual ~AnimationWriter() = default;
    AnimationWriter(const AnimationWriter&) = delete;
    AnimationWriter& operator=(const AnimationWriter&) = delete;

    // The next frame, settings' size, sRGB-encoded RGBA as the devices read it back.
    virtual Result<bool> add(const render::Image& frame) = 0;
    // Flushes the encoder, writes the container's trailer and renames the
    // file onto its path. After a failed add() or finish(), nothing more is
    // written and the path is left as it was.
    virtual Result<bool> finish() = 0;
    virtual int frames_added() const = 0;

  protected:
    AnimationWriter() = default;
};

// check_settings, the module, then check_output_target(path), the temporary
// file beside it, the encoder and the container's header. Errors name
// `path`; a module that cannot be loaded is named with what dlopen said and
// what to install.
Result<std::unique_ptr<AnimationWriter>> open_animation(const std::string& path,
                                                        const AnimationSettings& settings);

// Where open_animation looks for the module, in order: $ATTITUDE_MEDIA_MODULE
// when set and not empty; PREFIX/lib/attitude/attitude-media.so beside an
// installed PREFIX/bin/attitude; the build tree's own copy.
std::vector<std::string> media_module_candidates();
// The first candidate that exists, if any (attitude --media-module).
std::optional<std::string> media_module_path();

// What the module's entry point fills in (one of the two).
struct OpenedWriter {
    std::unique_ptr<AnimationWriter> writer;
    std::string error;
};
// The module exports one C symbol of this type, named kMediaEntryPoint. The
// module and the program are built together, so C++ types may cross.
using MediaEntryPoint = void (*)(const char* path, const AnimationSettings* settings,
                                 OpenedWriter* out);
inline constexpr const char* kMediaEntryPoint = "attitude_media_open_v1";

}  // namespace attitude::media
