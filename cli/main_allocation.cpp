// The pips executable's global allocation functions (only the executable's: the libraries and
// their tests keep the standard ones). Every C++ allocation goes through allocate_large, so
// that the process's large buffers (images, textures and their mip levels, the tree's build
// arrays, ray streams, the sampler's grids) are served by huge pages (core/io/large_pages.h).
// These are the replaceable forms the others (array, nothrow, sized) call.

#include <cstdlib>
#include <new>

#include "core/io/large_pages.h"

void* operator new(std::size_t bytes) {
    if (void* p = pips::allocate_large(bytes)) return p;
    throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
    std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
    std::free(p);
}
