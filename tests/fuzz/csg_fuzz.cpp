// libFuzzer target: any bytes as the .csg file of a fixed scene with five useCSG objects (a
// mesh among them) and one plain shape. A scene with its trees or one pips::Error are the only
// allowed outcomes.

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/error.h"
#include "scene/csg_file.h"
#include "scene/iv_convert.h"

namespace {

constexpr const char* kOperands = R"(#Inventor V2.1 ascii
DEF a_useCSG Sphere {}
DEF b_useCSG Cube {}
DEF c_useCSG Cylinder {}
DEF d_useCSG Sphere { radius 0.5 }
DEF m_useCSG Separator { Coordinate3 { point [ 0 0 0, 1 0 0, 0 1 0 ] } FaceSet {} }
DEF plain Cube {}
)";

const pips::scene::Description& operands() {
    static const pips::scene::Description scene = pips::scene::read_iv(kOperands, "fuzz.iv", "");
    return scene;
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    pips::scene::Description scene = operands();
    try {
        const pips::scene::CsgFile csg = pips::scene::parse_csg(
            std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.csg");
        pips::scene::apply_csg(csg, scene);
    } catch (const pips::Error&) {
    }
    return 0;
}
