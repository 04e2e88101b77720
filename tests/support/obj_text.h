#pragma once
// OBJ text for tests of the OBJ reader.

#include <cmath>
#include <string>

namespace pips::test {

/// One face of `corners` corners on an arc of the unit circle in z = 0, `step` radians apart
/// (convex while corners * step < 2 pi), after its vertices: "v ...\n" lines, then "f 1 2 ...".
inline std::string obj_polygon(int corners, double step) {
    std::string text;
    for (int i = 0; i < corners; ++i)
        text.append("v ")
            .append(std::to_string(std::cos(i * step)))
            .append(" ")
            .append(std::to_string(std::sin(i * step)))
            .append(" 0\n");
    text += "f";
    for (int i = 1; i <= corners; ++i) text.append(1, ' ').append(std::to_string(i));
    return text;
}

} // namespace pips::test
