#pragma once
// A float RGB image: the film a render resolves into, and what image readers return.

#include <cassert>
#include <cstddef>
#include <string>
#include <vector>

namespace pips {

/// Linear float RGB, interleaved, row-major with the top row first, plus optional named extra
/// channels (AOVs such as depth or traversal cost) that only the EXR writer stores.
struct Image {
    /// One extra channel, width * height values in the same pixel order as rgb.
    struct Channel {
        std::string name;
        std::vector<float> values;
    };

    int width = 0;
    int height = 0;
    std::vector<float> rgb;
    std::vector<Channel> channels;

    Image() = default;
    Image(int w, int h) : width(w), height(h), rgb(std::size_t(w) * std::size_t(h) * 3, 0.0f) {}

    std::size_t pixel_count() const { return std::size_t(width) * std::size_t(height); }
    float* pixel(int x, int y) {
        assert(x >= 0 && x < width && y >= 0 && y < height);
        return rgb.data() + (std::size_t(y) * std::size_t(width) + std::size_t(x)) * 3;
    }
    const float* pixel(int x, int y) const {
        assert(x >= 0 && x < width && y >= 0 && y < height);
        return rgb.data() + (std::size_t(y) * std::size_t(width) + std::size_t(x)) * 3;
    }
    /// Adds a zero-filled extra channel and returns its values. The reference is invalidated by
    /// the next add_channel (channels may reallocate); the values' buffer, values.data(), moves
    /// with its vector and stays valid.
    std::vector<float>& add_channel(std::string name) {
        channels.push_back({std::move(name), std::vector<float>(pixel_count(), 0.0f)});
        return channels.back().values;
    }
};

} // namespace pips
