// libFuzzer target: any bytes through the .iv reader, parse and scene building both. A
// Description or one pips::Error are the only allowed outcomes; a crash, a sanitizer report,
// another exception type, a hang or runaway memory is a bug. The OBJ files File nodes name are
// looked for in a folder that does not exist (an error each), unless their names are absolute
// or climb out of it with "..".

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/error.h"
#include "scene/iv_convert.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    pips::scene::ReadLimits limits;
    // Small enough that USE chains stay inside the fuzzer's time and memory limits; the limits
    // themselves are what is being exercised, not their default sizes.
    limits.max_node_visits = std::size_t(1) << 16;
    limits.max_triangles = std::size_t(1) << 18;
    try {
        const pips::scene::Description d =
            pips::scene::read_iv(std::string_view(reinterpret_cast<const char*>(data), size),
                                 "fuzz.iv", "textures", limits);
        (void)d;
    } catch (const pips::Error&) {
    }
    return 0;
}
