#pragma once
// Allocations that transparent huge pages serve: one of 2 MiB or more goes on a 2 MiB boundary
// and is offered to the kernel with MADV_HUGEPAGE, so that first touching it takes one page
// fault per 2 MiB rather than one per 4 KiB. On the virtual machines pips is measured on a
// fault costs microseconds: a default 320x240 render of twocards took 27,000 of them reading
// and filtering its textures (0.25 s of a 0.40 s scene load) and a 640x480 one 14,000 in the
// sampler's buffers (a tenth of its render time); docs/benchmarks.md, "Page faults". Embree
// offers its large allocations huge pages the same way.

#include <cstddef>
#include <cstdlib>
#include <new>

namespace pips {

/// Allocations at least this large are aligned to it and marked MADV_HUGEPAGE.
inline constexpr std::size_t kHugePage = std::size_t(2) << 20;

/// `bytes` of uninitialized memory aligned to `alignment` (a power of two), to be
/// released with std::free; nullptr when there is not enough. Without transparent huge pages (or
/// with them off) the memory works as well, page by page: the advice is only advice.
void* allocate_large(std::size_t bytes, std::size_t alignment = alignof(std::max_align_t)) noexcept;

/// A standard allocator on allocate_large, aligned to Align: std::vector<T,
/// LargePageAllocator<T>> is a vector whose large buffers are on huge pages.
template <class T, std::size_t Align = alignof(std::max_align_t)>
struct LargePageAllocator {
    using value_type = T;
    template <class U>
    struct rebind {
        using other = LargePageAllocator<U, Align>;
    };
    LargePageAllocator() = default;
    template <class U>
    LargePageAllocator(const LargePageAllocator<U, Align>&) noexcept {}

    T* allocate(std::size_t n) {
        if (n > ~std::size_t(0) / sizeof(T)) throw std::bad_array_new_length();
        void* p = allocate_large(n * sizeof(T), Align);
        if (!p) throw std::bad_alloc();
        return static_cast<T*>(p);
    }
    void deallocate(T* p, std::size_t) noexcept { std::free(p); }
    friend bool operator==(const LargePageAllocator&, const LargePageAllocator&) { return true; }
};

} // namespace pips
