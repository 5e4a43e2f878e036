#include "core/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace attitude {

namespace {

Result<bool> failed(const std::string& path, const std::string& temporary, const std::string& why) {
    ::unlink(temporary.c_str());
    return error(path + ": cannot write (" + why + ")");
}

}  // namespace

Result<bool> write_file_atomically(const std::string& path, std::span<const std::uint8_t> bytes) {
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
