// libFuzzer target: any bytes through the OBJ reader (tinyobjloader, then our checks and the
// meshes). A Description or one pips::Error are the only allowed outcomes; a crash, a sanitizer
// report, another exception type, a hang or runaway memory is a bug. The .mtl files a fuzzed
// mtllib names are looked for in a folder that does not exist (a warning each).

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/error.h"
#include "scene/obj_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    pips::scene::ReadLimits limits;
    limits.max_triangles = std::size_t(1) << 18; // within the fuzzer's memory limit
    try {
        const pips::scene::Description d =
            pips::scene::read_obj(std::string_view(reinterpret_cast<const char*>(data), size),
                                  "fuzz.obj", "no-such-folder", {}, limits);
        (void)d;
    } catch (const pips::Error&) {
    }
    return 0;
}
