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

// PATH.tmp-PID, created exclusively (an existing file of that name is
// neither followed nor truncated), written, closed, renamed onto PATH.
// Errors name the path: "PATH: cannot write (No such file or directory)".
// Safe to call from any thread for different paths.
Result<bool> write_file_atomically(const std::string& path, std::span<const std::uint8_t> bytes);
Result<bool> write_file_atomically(const std::string& path, std::string_view text);

}  // namespace attitude
