#include "scene/load.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include "core/error.h"
#include "scene/csg_file.h"
#include "scene/iv_convert.h"
#include "scene/obj_file.h"

namespace pips::scene {

namespace {

/// A scene file's bytes, mapped from the page cache when it is a regular file. Reading into
/// fresh memory costs a page fault per 4 KiB, which on the machines we measure on took as long
/// as parsing a large scene (180 ms of 600 for 46 MB); a mapping of cached pages takes 2 ms.
/// Other files (pipes, /proc) are read.
class FileBytes {
public:
    explicit FileBytes(const std::filesystem::path& path) {
        std::error_code ec;
        if (std::filesystem::is_directory(path, ec))
            throw Error("cannot read '" + path.string() + "': it is a directory");
        const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
        if (fd < 0) throw Error("cannot read '" + path.string() + "': " + std::strerror(errno));
        struct stat st {};
        if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0) {
            void* m = ::mmap(nullptr, std::size_t(st.st_size), PROT_READ,
                             MAP_PRIVATE | MAP_POPULATE, fd, 0);
            if (m != MAP_FAILED) {
                map_ = m;
                size_ = std::size_t(st.st_size);
            }
        }
        ::close(fd);
        // Not mappable, or a size of 0 that may not be true (/proc): read it.
        if (!map_) copy_ = read_file_bytes(path);
    }
    FileBytes(const FileBytes&) = delete;
    FileBytes& operator=(const FileBytes&) = delete;
    ~FileBytes() {
        if (map_) ::munmap(map_, size_);
    }
    std::string_view view() const {
        return map_ ? std::string_view(static_cast<const char*>(map_), size_) : copy_;
    }

private:
    void* map_ = nullptr;
    std::size_t size_ = 0;
    std::string copy_;
};

} // namespace

std::string read_file_bytes(const std::filesystem::path& path) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec))
        throw Error("cannot read '" + path.string() + "': it is a directory");
    // One fread into a buffer of the file's size: through an ifstream the read of a large scene
    // cost as much as parsing it.
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
    if (!f) throw Error("cannot read '" + path.string() + "': " + std::strerror(errno));
    std::string bytes;
    const std::uintmax_t size = std::filesystem::file_size(path, ec);
    if (!ec && size > 0) {
        bytes.resize(std::size_t(size));
        bytes.resize(std::fread(bytes.data(), 1, bytes.size(), f.get()));
    }
    // Files whose size is not known in advance (pipes, /proc) are read in chunks.
    char chunk[65536];
    for (std::size_t n; (n = std::fread(chunk, 1, sizeof chunk, f.get())) > 0;)
        bytes.append(chunk, n);
    if (std::ferror(f.get()))
        throw Error("cannot read '" + path.string() + "': " + std::strerror(errno));
    return bytes;
}

namespace {

/// The CSG part of loading: the trees of csg_text applied to d, or, without a .csg file, the
/// check that no shape waits for one.
Description with_csg(Description d, const std::filesystem::path& csg_path,
                     const std::optional<std::string>& csg_text, const ReadLimits& limits) {
    if (!csg_text) {
        require_no_csg_operands(d, "'" + csg_path.string() + "'; --csg names another");
        return d;
    }
    apply_csg(parse_csg(*csg_text, csg_path.string(), limits), d, limits);
    return d;
}

} // namespace

Description load_scene_text(const std::filesystem::path& iv_path, std::string_view iv_text,
                            const std::filesystem::path& csg_path,
                            const std::optional<std::string>& csg_text, const WarningSink& warn,
                            const ReadLimits& limits) {
    return with_csg(read_iv(iv_text, iv_path.string(), iv_path.parent_path(), limits, warn),
                    csg_path, csg_text, limits);
}

Description load_scene(const std::filesystem::path& iv_path,
                       const std::optional<std::filesystem::path>& csg_path,
                       const WarningSink& warn, const ReadLimits& limits) {
    if (is_obj_path(iv_path)) {
        if (csg_path)
            throw Error(iv_path.string() +
                        ": an OBJ mesh takes no .csg file (those are for .iv scenes)");
        return load_obj(iv_path, warn, limits);
    }
    Description d = [&] {
        const FileBytes text(iv_path);
        return read_iv(text.view(), iv_path.string(), iv_path.parent_path(), limits, warn);
    }();
    const std::filesystem::path csg =
        csg_path ? *csg_path : std::filesystem::path(iv_path).replace_extension(".csg");
    std::error_code ec;
    std::optional<std::string> csg_text;
    if (csg_path || std::filesystem::exists(csg, ec)) csg_text = read_file_bytes(csg);
    return with_csg(std::move(d), csg, csg_text, limits);
}

} // namespace pips::scene
