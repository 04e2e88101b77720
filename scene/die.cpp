#include "scene/die.h"

#include <cctype>
#include <cmath>
#include <vector>

#include "core/error.h"
#include "scene/iv_write.h"

namespace pips::scene {

namespace {

/// Face value -> (axis, sign): +z 1, +x 2, +y 3, -y 4, -x 5, -z 6.
constexpr int kAxis[7] = {0, 2, 0, 1, 1, 0, 2};
constexpr float kSign[7] = {0, 1, 1, 1, -1, -1, -1};

Vec3 axis_vector(int axis, float length) {
    return {axis == 0 ? length : 0.0f, axis == 1 ? length : 0.0f, axis == 2 ? length : 0.0f};
}

/// Pip positions of each value on its face, in units of the spacing along the face's two axes
/// (the next two axes after the normal's, cyclically). 2 and 3 run along a diagonal, 6 in two
/// columns.
std::vector<std::pair<int, int>> pip_layout(int value) {
    switch (value) {
    case 1:
        return {{0, 0}};
    case 2:
        return {{-1, -1}, {1, 1}};
    case 3:
        return {{-1, -1}, {0, 0}, {1, 1}};
    case 4:
        return {{-1, -1}, {1, -1}, {-1, 1}, {1, 1}};
    case 5:
        return {{-1, -1}, {1, -1}, {0, 0}, {-1, 1}, {1, 1}};
    default:
        return {{-1, -1}, {-1, 0}, {-1, 1}, {1, -1}, {1, 0}, {1, 1}};
    }
}

bool plain_word(const std::string& s) {
    if (s.empty() || !std::isalpha(static_cast<unsigned char>(s[0]))) return false;
    for (char c : s)
        if (!std::isalnum(static_cast<unsigned char>(c))) return false;
    return true;
}

/// Appends nodes to a tree in prefix order.
struct TreeBuilder {
    CsgTree& tree;

    int leaf(std::uint32_t shape) {
        CsgNode n;
        n.operand = {ShapeRef::Kind::shape, shape};
        tree.nodes.push_back(n);
        return int(tree.nodes.size() - 1);
    }
    template <class L, class R>
    int op(CsgOp o, const L& left, const R& right) {
        CsgNode n;
        n.op = o;
        tree.nodes.push_back(n);
        const int i = int(tree.nodes.size() - 1);
        const int l = left();
        tree.nodes[std::size_t(i)].left = l;
        const int r = right();
        tree.nodes[std::size_t(i)].right = r;
        return i;
    }
    /// A balanced union of shapes [lo, hi), so that depth grows with the log of the count.
    int unite(std::uint32_t lo, std::uint32_t hi) {
        if (hi - lo == 1) return leaf(lo);
        const std::uint32_t mid = lo + (hi - lo) / 2;
        return op(
            CsgOp::unite, [&] { return unite(lo, mid); }, [&] { return unite(mid, hi); });
    }
};

} // namespace

Vec3 die_face_normal(int value) {
    if (value < 1 || value > 6)
        throw Error("die: a face shows 1 to 6, not " + std::to_string(value));
    return axis_vector(kAxis[value], kSign[value]);
}

DieParts add_die(Description& d, const DieOptions& o) {
    const float h = 0.5f * o.size, re = o.edge_radius, rp = o.pip_radius;
    if (!(o.size > 0) || !std::isfinite(o.size)) throw Error("die: size must be greater than 0");
    if (!(re > 0) || !(re < h))
        throw Error("die: edge radius must be greater than 0 and less than half the size");
    if (!(rp > 0) || !(o.pip_depth > 0) || !(o.pip_depth <= rp))
        throw Error("die: pip radius must be greater than 0 and pip depth 0 to the pip radius");
    const float footprint = std::sqrt(rp * rp - (rp - o.pip_depth) * (rp - o.pip_depth));
    if (!(o.pip_spacing >= 0) || o.pip_spacing + footprint > h - re)
        throw Error("die: the pips reach the rounded edges (spacing + pip footprint must stay "
                    "within size / 2 - edge radius)");
    if (!(o.ior >= 1 && o.ior <= 10)) throw Error("die: ior must be 1 to 10");
    if (!plain_word(o.name))
        throw Error("die: name '" + o.name + "' must be a letter then letters and digits");
    if (o.placement.determinant() == 0 || !std::isfinite(o.placement.determinant()))
        throw Error("die: the placement is singular");

    DieParts parts;
    const std::string ior = "_ior" + name_flag_number(o.ior);
    Material plastic;
    plastic.name = o.name + "Plastic" + ior + "_refl0p1";
    plastic.diffuse = o.colour;
    plastic.ambient = o.colour * 0.3f;
    plastic.specular = {0.6f, 0.6f, 0.6f};
    plastic.shininess = 0.8f;
    plastic.transparency = o.transparency;
    plastic.index_of_refraction = o.ior;
    plastic.reflectivity = {0.1f, 0.1f, 0.1f};
    parts.body_material = std::uint32_t(d.materials.size());
    d.materials.push_back(plastic);
    Material paint;
    paint.name = o.name + "Pip";
    paint.diffuse = o.pip_colour;
    paint.ambient = o.pip_colour * 0.3f;
    paint.specular = {0.1f, 0.1f, 0.1f};
    paint.reflectivity = paint.specular;
    paint.shininess = 0.3f;
    parts.pip_material = std::uint32_t(d.materials.size());
    d.materials.push_back(paint);

    parts.first_shape = std::uint32_t(d.shapes.size());
    auto add = [&](ShapeKind kind, const std::string& name, const Affine& local,
                   std::uint32_t material) {
        Shape s;
        s.kind = kind;
        s.name = name;
        s.object_to_world = o.placement * local;
        s.part_materials.fill(material);
        s.csg_operand = true;
        d.shapes.push_back(s);
        return d.shapes.back();
    };
    const std::string body = "_useCSG" + ior + "_refl0p1";
    // The cube.
    add(ShapeKind::cube, o.name + "Body" + body, Affine::identity(), parts.body_material);
    d.shapes.back().size = {o.size, o.size, o.size};
    // The 12 edges: along axis a, at signs (s1, s2) on the other two axes b, c.
    const float margin = 0.05f * o.size;
    struct Edge {
        int a;
        float s1, s2;
    };
    std::vector<Edge> edges;
    for (int a = 0; a < 3; ++a)
        for (float s1 : {-1.0f, 1.0f})
            for (float s2 : {-1.0f, 1.0f}) edges.push_back({a, s1, s2});
    // Prisms cut away the edge's re x re square (and a margin outside the cube).
    int k = 0;
    for (const Edge& e : edges) {
        const int b = (e.a + 1) % 3, c = (e.a + 2) % 3;
        const float off = h - re + 0.5f * (re + margin);
        const Vec3 centre = axis_vector(b, e.s1 * off) + axis_vector(c, e.s2 * off);
        Vec3 size = axis_vector(e.a, o.size + 2 * margin) + axis_vector(b, re + margin) +
                    axis_vector(c, re + margin);
        add(ShapeKind::cube, o.name + "EdgeCut_" + std::to_string(++k) + body,
            Affine::translate(centre), parts.body_material);
        d.shapes.back().size = size;
    }
    // Cylinders round the edges between the corner spheres: object y turned to axis a.
    k = 0;
    for (const Edge& e : edges) {
        const int b = (e.a + 1) % 3, c = (e.a + 2) % 3;
        const Vec3 centre = axis_vector(b, e.s1 * (h - re)) + axis_vector(c, e.s2 * (h - re));
        Affine turn;
        turn.cy = axis_vector(e.a, 1);
        turn.cz = axis_vector(b, 1);
        turn.cx = axis_vector(c, 1); // (c, a, b) is a cyclic, right-handed frame
        turn.p = centre;
        add(ShapeKind::cylinder, o.name + "Edge_" + std::to_string(++k) + body, turn,
            parts.body_material);
        d.shapes.back().radius = re;
        d.shapes.back().height = o.size - 2 * re;
    }
    // Spheres round the corners.
    k = 0;
    for (float sx : {-1.0f, 1.0f})
        for (float sy : {-1.0f, 1.0f})
            for (float sz : {-1.0f, 1.0f}) {
                add(ShapeKind::sphere, o.name + "Corner_" + std::to_string(++k) + body,
                    Affine::translate(Vec3{sx, sy, sz} * (h - re)), parts.body_material);
                d.shapes.back().radius = re;
            }
    const auto pips_first = std::uint32_t(d.shapes.size());
    // The pips: spheres whose caps reach pip_depth below each face.
    for (int value = 1; value <= 6; ++value) {
        const int a = kAxis[value], b = (a + 1) % 3, c = (a + 2) % 3;
        const Vec3 n = axis_vector(a, kSign[value]);
        int p = 0;
        for (const auto& [u, v] : pip_layout(value)) {
            const Vec3 centre = n * (h + rp - o.pip_depth) +
                                axis_vector(b, float(u) * o.pip_spacing) +
                                axis_vector(c, float(v) * o.pip_spacing);
            add(ShapeKind::sphere,
                o.name + "Pip_" + std::to_string(value) + "_" + std::to_string(++p) + "_useCSG",
                Affine::translate(centre), parts.pip_material);
            d.shapes.back().radius = rp;
        }
    }
    const auto end = std::uint32_t(d.shapes.size());
    parts.leaves = int(end - parts.first_shape);

    // - (+ (- cube prisms) (+ cylinders spheres)) pips
    CsgTree tree;
    tree.name = o.name;
    TreeBuilder t{tree};
    const std::uint32_t cube = parts.first_shape, prisms = cube + 1, cylinders = prisms + 12,
                        spheres = cylinders + 12;
    t.op(
        CsgOp::subtract,
        [&] {
            return t.op(
                CsgOp::unite,
                [&] {
                    return t.op(
                        CsgOp::subtract, [&] { return t.leaf(cube); },
                        [&] { return t.unite(prisms, cylinders); });
                },
                [&] {
                    return t.op(
                        CsgOp::unite, [&] { return t.unite(cylinders, spheres); },
                        [&] { return t.unite(spheres, pips_first); });
                });
        },
        [&] { return t.unite(pips_first, end); });
    parts.tree = std::uint32_t(d.csg_trees.size());
    d.csg_trees.push_back(std::move(tree));
    return parts;
}

} // namespace pips::scene
