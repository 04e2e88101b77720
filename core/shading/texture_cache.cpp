#include "core/shading/texture_cache.h"

#include <exception>
#include <filesystem>
#include <system_error>

#include "core/image/image_io.h"

namespace pips {

namespace {

// The cache key of path: absolute, links and dot segments resolved as far as the path exists
// (weakly_canonical), or merely absolute and normalised where the file system will not say.
std::string resolved(const std::string& path) {
    namespace fs = std::filesystem;
    std::error_code ec;
    fs::path p = fs::weakly_canonical(fs::absolute(fs::path(path), ec), ec);
    if (ec) p = fs::absolute(fs::path(path), ec).lexically_normal();
    if (ec) return path;
    return p.string();
}

} // namespace

std::shared_ptr<const Texture> TextureCache::get(const std::string& path, TextureKind kind) {
    const Key key{resolved(path), kind};
    std::promise<std::shared_ptr<const Texture>> promise;
    std::shared_future<std::shared_ptr<const Texture>> pending;
    {
        const std::lock_guard<std::mutex> lock(mutex_);
        const auto it = entries_.find(key);
        if (it != entries_.end())
            pending = it->second;
        else
            entries_.emplace(key, promise.get_future().share());
    }
    // Another thread has read the file or is reading it: wait outside the lock.
    if (pending.valid()) return pending.get();
    try {
        const Encoding encoding = kind == TextureKind::colour ? Encoding::srgb : Encoding::linear;
        auto texture = std::make_shared<const Texture>(read_image(path, encoding), kind);
        promise.set_value(texture);
        const std::lock_guard<std::mutex> lock(mutex_);
        ++loads_;
        return texture;
    } catch (...) {
        // Threads already waiting get the same error; later calls try the file again.
        promise.set_exception(std::current_exception());
        const std::lock_guard<std::mutex> lock(mutex_);
        entries_.erase(key);
        throw;
    }
}

std::size_t TextureCache::loads() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return loads_;
}

std::size_t TextureCache::size() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return entries_.size();
}

} // namespace pips
