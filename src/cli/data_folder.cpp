// Where attitude's data lives (the bundled aircraft, the preset scenarios,
// the example golden suite), for a build tree and for an installed copy.
//
// In this order:
//   1. $ATTITUDE_DATA_DIR, when set and not empty (used as given: a wrong
//      folder gives errors naming the files it lacks);
//   2. the installed data beside the executable (an installed copy:
//      PREFIX/bin/attitude finds PREFIX/share/attitude, wherever PREFIX is;
//      the relative path is the install layout's, ATTITUDE_DATA_FROM_BIN);
//   3. the checkout's assets/ (a build tree: build/attitude), compiled in;
//   4. else 2's path, so that the error names where an install puts it.
// The first of 2 and 3 that holds aircraft.glb wins.
#include <cstdlib>
#include <filesystem>
#include <system_error>

#include "cli/commands.hpp"

namespace attitude::cli {

namespace {

namespace fs = std::filesystem;

fs::path installed_data_folder() {
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (ec) return {};
    return (exe.parent_path() / ATTITUDE_DATA_FROM_BIN).lexically_normal();
}

bool holds_data(const fs::path& folder) {
    std::error_code ec;
    return !folder.empty() && fs::is_regular_file(folder / "aircraft.glb", ec);
}

}  // namespace

std::string data_folder() {
    if (const char* env = std::getenv("ATTITUDE_DATA_DIR"); env && *env) return env;
    const fs::path installed = installed_data_folder();
    if (holds_data(installed)) return installed.string();
    const fs::path source = ATTITUDE_SOURCE_DATA_DIR;
    if (holds_data(source)) return source.string();
    return installed.empty() ? source.string() : installed.string();
}

}  // namespace attitude::cli
