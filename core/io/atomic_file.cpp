#include "core/io/atomic_file.h"

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>

#include <fcntl.h>
#include <unistd.h>

#include "core/error.h"

namespace pips {

namespace {

[[noreturn]] void fail(const std::string& path, int error) {
    throw Error("cannot write '" + path + "': " + std::strerror(error));
}

// Creating the file with O_EXCL both checks that the directory is writable before any work is
// done and guarantees that no other writer (another thread, or a process reusing our pid after a
// crash) shares the name.
std::string create_temp_file(const std::string& path) {
    static std::atomic<unsigned long> counter{0};
    const std::string prefix = path + ".tmp." + std::to_string(long(::getpid())) + ".";
    for (;;) {
        std::string temp = prefix + std::to_string(counter.fetch_add(1));
        const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
        if (fd >= 0) {
            ::close(fd);
            return temp;
        }
        if (errno != EEXIST) fail(path, errno);
    }
}

// Without this, a crash shortly after the rename can leave an empty or partial file on file
// systems that delay allocation (ext4, xfs): the rename would be durable before the data.
void sync_file(const std::string& temp, const std::string& path) {
    const int fd = ::open(temp.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) fail(path, errno);
    const int result = ::fsync(fd);
    const int error = errno;
    ::close(fd);
    if (result != 0 && error != EINVAL) fail(path, error); // EINVAL: no syncing on this file
}

} // namespace

void write_atomically(const std::string& path,
                      const std::function<void(const std::string& temp_path)>& write) {
    const std::string temp = create_temp_file(path);
    try {
        write(temp);
        sync_file(temp, path);
        if (std::rename(temp.c_str(), path.c_str()) != 0) fail(path, errno);
    } catch (...) {
        std::remove(temp.c_str());
        throw;
    }
}

} // namespace pips
