// The one way attitude writes a file it produces (PNGs, scenario exports,
// golden records and reports): the bytes go to a temporary file beside the
// target, which is then renamed over it, so that a reader sees the old file
// or the whole new one, never a part, and a failed write leaves the target
// as it was.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "core/result.hpp"

namespace attitude {

// Whether attitude may write PATH: a new name in an existing folder, or a
// regular file (replaced whole). Anything else at PATH is someone else's
// and is refused, untouched: a symbolic link (never followed, never
// replaced), a folder, a device (/dev/null), a FIFO, a socket. The error
// names the path and what is there.
Result<bool> check_output_target(const std::string& path);

// check_output_target, then PATH.tmp-PID, created exclusively (an existing
// file of that name is neither followed nor truncated), written, closed,
// renamed onto PATH.
// Errors name the path: "PATH: cannot write (No such file or directory)".
// Safe to call from any thread for different paths.
Result<bool> write_file_atomically(const std::string& path, std::span<const std::uint8_t> bytes);
Result<bool> write_file_atomically(const std::string& path, std::string_view text);

}  // namespace attitude
