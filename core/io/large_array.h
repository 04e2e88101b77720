#pragma once
// An uninitialized array for the renderer's large, short-lived buffers (the sampler's grids and
// sample slabs), from allocate_large (core/io/large_pages.h): huge pages where it is large, and
// no time spent zeroing what is written whole anyway.

#include <cstddef>
#include <cstdlib>
#include <memory>
#include <type_traits>
#include <utility>

#include "core/io/large_pages.h"

namespace pips {

template <class T>
class LargeArray {
    static_assert(std::is_trivially_default_constructible_v<T> &&
                      std::is_trivially_destructible_v<T>,
                  "the elements are left uninitialized and never destroyed");

public:
    LargeArray() = default;
    explicit LargeArray(std::size_t n) : size_(n) {
        if (n > 0) data_.reset(LargePageAllocator<T, alignof(T)>().allocate(n));
    }

    LargeArray(LargeArray&& o) noexcept
        : data_(std::move(o.data_)), size_(std::exchange(o.size_, 0)) {}
    LargeArray& operator=(LargeArray&& o) noexcept {
        data_ = std::move(o.data_);
        size_ = std::exchange(o.size_, 0);
        return *this;
    }

    T* data() { return data_.get(); }
    const T* data() const { return data_.get(); }
    std::size_t size() const { return size_; }
    T& operator[](std::size_t i) { return data_.get()[i]; }
    const T& operator[](std::size_t i) const { return data_.get()[i]; }
    T* begin() { return data(); }
    T* end() { return data() + size_; }

private:
    struct Free {
        void operator()(T* p) const { std::free(p); }
    };
    std::unique_ptr<T, Free> data_;
    std::size_t size_ = 0;
};

} // namespace pips
