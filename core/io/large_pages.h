#pragma once
// Allocations that transparent huge pages serve: one of 2 MiB or more goes on a 2 MiB boundary
// and is offered to the kernel with MADV_HUGEPAGE, so that first touching it takes one page
// fault per 2 MiB rather than one per 4 KiB. On the virtual machines pips is measured on a
// fault costs microseconds: a default 320x240 render of twocards took 27,000 of them reading
// and filtering its textures (0.25 s of a 0.40 s scene load) and a 640x480 one 14,000 in the
// sampler's buffers (a tenth of its render time); docs/benchmarks.md, "Page faults". Embree
// offers its large allocations huge pages the same way.

#include <cstddef>

namespace pips {

/// Allocations at least this large are aligned to it and marked MADV_HUGEPAGE.
inline constexpr std::size_t kHugePage = std::size_t(2) << 20;

/// `bytes` of uninitialized memory, to be released with std::free; nullptr when there is not
/// enough. Without transparent huge pages (or with them off) the memory works as well, page by
/// page: the advice is only advice.
void* allocate_large(std::size_t bytes) noexcept;

} // namespace pips
