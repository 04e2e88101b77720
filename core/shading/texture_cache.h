#pragma once
// TextureCache: every texture file read and decoded once, shared by every material that names it.

#include <cstddef>
#include <future>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <utility>

#include "core/shading/texture.h"

namespace pips {

/// Texture files by their resolved path and kind. Thread-safe: concurrent requests for one file
/// wait for a single read; different files load in parallel. Textures stay alive as long as the
/// cache or any holder of the returned pointer does.
class TextureCache {
public:
    /// The texture at path decoded as kind wants: colour maps sRGB-decoded to three planes, scalar
    /// maps read linear into one (the red channel); EXR files are linear either way. The key is
    /// the absolute path with symbolic links, "." and ".." resolved, so two spellings of one file
    /// share an entry; the same file as colour and as scalar is two entries.
    ///
    /// Throws pips::Error naming path (as given) when the file is missing, unreadable or not an
    /// image; the caller adds which object asked. Failures are not cached: a later call tries
    /// again.
    std::shared_ptr<const Texture> get(const std::string& path, TextureKind kind);

    /// Files read and decoded so far (successful reads only).
    std::size_t loads() const;
    /// Textures held.
    std::size_t size() const;

private:
    using Key = std::pair<std::string, TextureKind>;
    mutable std::mutex mutex_;
    std::map<Key, std::shared_future<std::shared_ptr<const Texture>>> entries_;
    std::size_t loads_ = 0;
};

} // namespace pips
