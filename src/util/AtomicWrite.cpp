#include "flexfold/util/AtomicWrite.h"

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include <fcntl.h>
#include <unistd.h>

namespace flexfold {

namespace {

std::string reason(int err) {
    return std::strerror(err);
}

}  // namespace

std::string temporaryNameFor(const std::string& path) {
    static std::atomic<unsigned long> serial{0};
    return path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(++serial);
}

void commitTemporaryFile(const std::string& tmp, const std::string& path) {
    if (std::rename(tmp.c_str(), path.c_str()) != 0) {
        const int err = errno;
        std::remove(tmp.c_str());
        throw std::runtime_error("cannot rename '" + tmp + "' to '" + path + "': " + reason(err));
    }
}

void writeFileAtomically(const std::string& path, const std::string& text) {
    const std::string tmp = temporaryNameFor(path);
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) {
        throw std::runtime_error("cannot write '" + path + "': " + reason(errno));
    }
    auto fail = [&](const char* what, int err) {
        ::close(fd);
        ::unlink(tmp.c_str());
        throw std::runtime_error(std::string(what) + " '" + path + "': " + reason(err));
    };
    const char* p = text.data();
    std::size_t left = text.size();
    while (left > 0) {
        const ssize_t n = ::write(fd, p, left);
        if (n < 0) {
            if (errno == EINTR) continue;
            fail("error writing", errno);
        }
        p += n;
        left -= static_cast<std::size_t>(n);
    }
    if (::close(fd) != 0) {
        const int err = errno;
        ::unlink(tmp.c_str());
        throw std::runtime_error("error writing '" + path + "': " + reason(err));
    }
    commitTemporaryFile(tmp, path);
}

}  // namespace flexfold
