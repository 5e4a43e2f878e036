#include "core/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

namespace attitude {

namespace {

Result<bool> failed(const std::string& path, const std::string& temporary, const std::string& why) {
    ::unlink(temporary.c_str());
    return error(path + ": cannot write (" + why + ")");
}

}  // namespace

Result<bool> check_output_target(const std::string& path) {
    if (path.empty()) return error("an empty file name");
    struct stat st {};
    if (::lstat(path.c_str(), &st) == 0) {
        if (S_ISREG(st.st_mode)) return true;
        std::string what;
        if (S_ISLNK(st.st_mode)) {
            std::error_code ec;
            const auto target = std::filesystem::read_symlink(path, ec);
            what = "a symbolic link" + (ec ? std::string() : " (to " + target.string() + ")");
        } else if (S_ISDIR(st.st_mode)) {
            what = "a folder";
        } else if (S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode)) {
            what = "a device";
        } else if (S_ISFIFO(st.st_mode)) {
            what = "a FIFO";
        } else if (S_ISSOCK(st.st_mode)) {
            what = "a socket";
        } else {
            what = "not a regular file";
        }
        return error(
            path + ": is " + what +
            "; attitude writes only to a new name or over a regular file, and left it untouched");
    }
    if (errno != ENOENT) return error(path + ": " + std::strerror(errno));
    const std::filesystem::path parent = std::filesystem::path(path).parent_path();
    std::error_code ec;
    if (!parent.empty() && !std::filesystem::is_directory(parent, ec))
        return error(path + ": there is no folder " + parent.string());
    return true;
}

Result<bool> write_file_atomically(const std::string& path, std::span<const std::uint8_t> bytes) {
    if (auto ok = check_output_target(path); !ok) return ok;
    const std::string temporary = path + ".tmp-" + std::to_string(::getpid());
    int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && errno == EEXIST) {
        // Left by an earlier process of the same id that died mid-write.
        ::unlink(temporary.c_str());
        fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    }
    if (fd < 0) return error(path + ": cannot write (" + std::strerror(errno) + ")");
    std::size_t done = 0;
    while (done < bytes.size()) {
        const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
            const std::string why = n < 0 ? std::strerror(errno) : "disk full?";
            ::close(fd);
            return failed(path, temporary, why);
        }
        done += static_cast<std::size_t>(n);
    }
    if (::close(fd) != 0) return failed(path, temporary, std::strerror(errno));
    if (std::rename(temporary.c_str(), path.c_str()) != 0)
        return failed(path, temporary, std::strerror(errno));
    return true;
}

Result<bool> write_file_atomically(const std::string& path, std::string_view text) {
    return write_file_atomically(
        path, std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(text.data()),
                                            text.size()));
}

}  // namespace attitude
