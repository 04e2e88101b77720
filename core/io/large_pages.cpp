#include "core/io/large_pages.h"

#include <cstdlib>

#include <sys/mman.h>

namespace pips {

void* allocate_large(std::size_t bytes) noexcept {
    if (bytes < kHugePage) return std::malloc(bytes == 0 ? 1 : bytes);
    if (bytes > ~std::size_t(0) - kHugePage) return nullptr;
    const std::size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
    void* p = std::aligned_alloc(kHugePage, rounded);
    if (p) (void)::madvise(p, rounded, MADV_HUGEPAGE);
    return p;
}

} // namespace pips
