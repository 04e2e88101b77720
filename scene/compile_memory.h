#pragma once
// What compiling a scene description into a World will take in memory, known before it starts:
// for render to fail at once, naming the need, when a scene is too large for the machine.

#include <cstdint>

#include "scene/description.h"

namespace pips::scene {

/// Bytes compile_scene(d) needs on top of d itself: the World's triangle arrays, surface
/// attributes and BVH (with the build's temporaries), and every texture file's float planes, mip
/// pyramid and decoded image, with the sizes read from the files' headers.
std::uint64_t compile_memory(const Description& d);

} // namespace pips::scene
