// Global allocation functions for the pips executables (the command line and pips_bench link
// them as the object library pips_allocation; the libraries and the tests keep the standard
// ones). Every C++ allocation goes through allocate_large, so that the process's large buffers
// (images, textures and their mip levels, the tree's build arrays, ray streams, the sampler's
// grids) are served by huge pages (core/io/large_pages.h). These are the replaceable forms the
// others (array, nothrow) call; over-aligned types (the tree's 64-byte wide nodes) take the
// aligned ones.

#include <cstdlib>
#include <new>

#include "core/io/large_pages.h"

void* operator new(std::size_t bytes) {
    if (void* p = pips::allocate_large(bytes)) return p;
    throw std::bad_alloc();
}
void* operator new(std::size_t bytes, std::align_val_t alignment) {
    if (void* p = pips::allocate_large(bytes, std::size_t(alignment))) return p;
    throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
    std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
    std::free(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
    std::free(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
    std::free(p);
}
