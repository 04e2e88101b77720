#include "core/io/large_pages.h"

#include <cstdlib>

#include <sys/mman.h>

namespace pips {

void* allocate_large(std::size_t bytes, std::size_t alignment) noexcept {
    if (bytes < kHugePage) {
        if (alignment <= alignof(std::max_align_t)) return std::malloc(bytes == 0 ? 1 : bytes);
        // aligned_alloc wants a size that is a multiple of the alignment.
        const std::size_t n = bytes == 0 ? 1 : bytes;
        return std::aligned_alloc(alignment, (n + alignment - 1) / alignment * alignment);
    }
    const std::size_t align = alignment > kHugePage ? alignment : kHugePage;
    if (bytes > ~std::size_t(0) - align) return nullptr;
    const std::size_t rounded = (bytes + align - 1) / align * align;
    void* p = std::aligned_alloc(align, rounded);
    if (p) (void)::madvise(p, rounded, MADV_HUGEPAGE);
    return p;
}

} // namespace pips
