#include "tests/support/extreme_scenes.h"

#include <cmath>
#include <functional>
#include <system_error>

#include "core/image/image.h"
#include "core/image/image_io.h"
#include "scene/die.h"

namespace pips::test {

namespace {

using scene::CsgNode;
using scene::CsgOp;
using scene::CsgTree;
using scene::Description;
using scene::LightKind;
using scene::MapSlot;
using scene::Mesh;
using scene::Shape;
using scene::ShapeKind;
using scene::ShapeRef;

/// prefix then n, for DEF-like names (built by appending: GCC 12 warns, wrongly, about
/// "literal" + std::string at -O3).
std::string numbered(const char* prefix, std::size_t n) {
    std::string s(prefix);
    s += std::to_string(n);
    return s;
}

std::uint32_t add_material(Description& d, const Vec3& diffuse, float transparency = 0.0f,
                           float ior = 1.5f) {
    scene::Material m;
    m.name = numbered("m", d.materials.size());
    m.diffuse = diffuse;
    m.ambient = diffuse * 0.25f;
    m.specular = {0.3f, 0.3f, 0.3f};
    m.reflectivity = m.specular;
    m.shininess = 0.5f;
    m.transparency = transparency;
    m.index_of_refraction = ior;
    d.materials.push_back(m);
    return std::uint32_t(d.materials.size() - 1);
}

std::uint32_t add_shape(Description& d, ShapeKind kind, const Affine& placement,
                        std::uint32_t material, bool operand = false) {
    Shape s;
    s.kind = kind;
    s.name = numbered(scene::to_string(kind), d.shapes.size());
    s.object_to_world = placement;
    s.part_materials.fill(material);
    s.csg_operand = operand;
    d.shapes.push_back(s);
    return std::uint32_t(d.shapes.size() - 1);
}

std::uint32_t add_sphere(Description& d, const Vec3& centre, float radius, std::uint32_t material,
                         bool operand = false) {
    const std::uint32_t i =
        add_shape(d, ShapeKind::sphere, Affine::translate(centre), material, operand);
    d.shapes[i].radius = radius;
    return i;
}

std::uint32_t add_box(Description& d, const Vec3& centre, const Vec3& size, std::uint32_t material,
                      bool operand = false) {
    const std::uint32_t i =
        add_shape(d, ShapeKind::cube, Affine::translate(centre), material, operand);
    d.shapes[i].size = size;
    return i;
}

Mesh& add_mesh(Description& d, std::vector<Vec3> positions,
               std::vector<std::array<std::uint32_t, 3>> triangles, std::uint32_t material) {
    Mesh m;
    m.name = numbered("mesh", d.meshes.size());
    m.positions = std::move(positions);
    m.triangles = std::move(triangles);
    m.triangle_materials.assign(m.triangles.size(), material);
    d.meshes.push_back(std::move(m));
    return d.meshes.back();
}

/// A square floor of side 2 * half in the plane y = y0, facing up.
void add_floor(Description& d, float half, float y0, std::uint32_t material) {
    add_mesh(d, {{-half, y0, -half}, {-half, y0, half}, {half, y0, half}, {half, y0, -half}},
             {{0, 1, 2}, {0, 2, 3}}, material);
}

/// A closed cube mesh (wound outward) of half side h about c, for mesh CSG operands.
Mesh& add_cube_mesh(Description& d, const Vec3& c, float h, std::uint32_t material) {
    std::vector<Vec3> p;
    for (int i = 0; i < 8; ++i)
        p.push_back(c + Vec3{i & 1 ? h : -h, i & 2 ? h : -h, i & 4 ? h : -h});
    // Each face counter-clockwise seen from outside.
    Mesh& m = add_mesh(d, p,
                       {{0, 2, 3},
                        {0, 3, 1}, // -z
                        {4, 5, 7},
                        {4, 7, 6}, // +z
                        {0, 1, 5},
                        {0, 5, 4}, // -y
                        {2, 6, 7},
                        {2, 7, 3}, // +y
                        {0, 4, 6},
                        {0, 6, 2}, // -x
                        {1, 3, 7},
                        {1, 7, 5}}, // +x
                       material);
    m.solid = true;
    m.csg_operand = true;
    return m;
}

void add_point_light(Description& d, const Vec3& position, float intensity = 1.0f) {
    scene::Light l;
    l.kind = LightKind::point;
    l.name = numbered("light", d.lights.size());
    l.position = position;
    l.intensity = intensity;
    d.lights.push_back(l);
}

void add_area_light(Description& d, const Vec3& corner, const Vec3& edge_u, const Vec3& edge_v) {
    scene::Light l;
    l.kind = LightKind::area;
    l.name = numbered("area", d.lights.size());
    l.corner = corner, l.edge_u = edge_u, l.edge_v = edge_v;
    l.colour = {1, 1, 1};
    d.lights.push_back(l);
}

void set_camera(Description& d, const Vec3& eye, const Vec3& at, const Vec3& up_hint = {0, 1, 0},
                float height_angle = 0.785398f) {
    scene::Camera c;
    c.position = eye;
    // As Camera::look_at: at - eye of 1e29 or 1e-31 has a square that float cannot hold.
    c.forward = normalize_scaled<1>(at - eye);
    const Vec3 right = normalize(cross(c.forward, up_hint));
    c.up = cross(right, c.forward);
    c.height_angle = height_angle;
    c.aspect_ratio = 4.0f / 3.0f;
    d.camera = c;
}

/// Appends a CSG tree; `build` adds its nodes through the two helpers and returns the root.
struct TreeMaker {
    CsgTree tree;
    int leaf(ShapeRef::Kind kind, std::uint32_t index) {
        CsgNode n;
        n.operand = {kind, index};
        tree.nodes.push_back(n);
        return int(tree.nodes.size() - 1);
    }
    int shape(std::uint32_t index) { return leaf(ShapeRef::Kind::shape, index); }
    int mesh(std::uint32_t index) { return leaf(ShapeRef::Kind::mesh, index); }
    /// An operator whose operands are made after it (nodes[0] stays the root).
    int op(CsgOp o, const std::function<int()>& left, const std::function<int()>& right) {
        CsgNode n;
        n.op = o;
        tree.nodes.push_back(n);
        const int i = int(tree.nodes.size() - 1);
        const int l = left();
        const int r = right();
        tree.nodes[std::size_t(i)].left = l;
        tree.nodes[std::size_t(i)].right = r;
        return i;
    }
};

void add_tree(Description& d, TreeMaker&& t) {
    t.tree.name = numbered("tree", d.csg_trees.size());
    d.csg_trees.push_back(std::move(t.tree));
}

/// A 4x4 texture with values from 0 to 1 (difftex and bumpmap of the degenerate-UV case).
std::string texture_file(const std::filesystem::path& scratch) {
    std::filesystem::create_directories(scratch);
    const std::filesystem::path path = scratch / "extreme_texture.png";
    if (!std::filesystem::exists(path)) {
        Image img(4, 4);
        for (std::size_t i = 0; i < img.rgb.size(); ++i) img.rgb[i] = float((i * 7) % 16) / 15.0f;
        write_image(img, path.string());
    }
    return path.string();
}

ExtremeScene degenerate_triangles() {
    ExtremeScene s{"degenerate_triangles",
                   "zero-area, repeated-vertex, collinear and sliver triangles over a floor"};
    Description& d = s.description;
    const std::uint32_t grey = add_material(d, {0.7f, 0.7f, 0.7f});
    const std::uint32_t red = add_material(d, {0.8f, 0.1f, 0.1f});
    add_floor(d, 10, -1, grey);
    const Vec3 a{-1, 0, 0}, b{1, 0, 0}, c{0, 1, 0};
    add_mesh(d,
             {a,
              b,
              c,
              (a + b) * 0.5f,
              {0, 1e-7f, 0},
              {-50, 0.5f, -1},
              {50, 0.5f, -1},
              {50, 0.5f + 1e-5f, -1},
              {0.3f, 0.2f, 0.5f},
              {0.3f, 0.2f, 0.5f + 1e-30f}},
             {{0, 0, 0},  // all three corners one point
              {0, 0, 1},  // a repeated vertex
              {0, 1, 3},  // collinear: the midpoint of a b
              {0, 1, 4},  // a sliver 1e-7 high
              {5, 6, 7},  // a sliver 100 long, 1e-5 wide
              {8, 9, 8},  // two corners 1e-30 apart (the same float)
              {0, 2, 1}}, // and one proper triangle, seen from the back
             red);
    add_point_light(d, {2, 5, 4});
    set_camera(d, {0, 0.5f, 4}, {0, 0.3f, 0});
    s.min_lit_fraction = 0.5f; // the floor fills the lower half and more
    return s;
}

ExtremeScene extreme_normals() {
    ExtremeScene s{"extreme_normals",
                   "vertex normals opposite to the face and in its plane, interpolating to zero"};
    Description& d = s.description;
    const std::uint32_t grey = add_material(d, {0.7f, 0.7f, 0.7f});
    Mesh& m =
        add_mesh(d, {{-2, -2, 0}, {2, -2, 0}, {2, 2, 0}, {-2, 2, 0}}, {{0, 1, 2}, {0, 2, 3}}, grey);
    // Corner 0 along the face normal, 2 against it (the diagonal 0-2 shared by both triangles
    // interpolates through zero), 1 and 3 in the plane of the face.
    m.normals = {{0, 0, 1}, {1, 0, 0}, {0, 0, -1}, {0, 1, 0}};
    m.normal_indices = {{0, 1, 2}, {0, 2, 3}};
    add_point_light(d, {1, 1, 3});
    set_camera(d, {0, 0, 2.5f}, {0, 0, 0});
    s.min_lit_fraction = 0.99f; // the quad fills the view; ambient light everywhere
    return s;
}

ExtremeScene degenerate_uvs(const std::filesystem::path& scratch) {
    ExtremeScene s{"degenerate_uvs",
                   "texture and bump maps on triangles with one or collinear texture "
                   "coordinates, and a bumped sphere seen at its pole"};
    Description& d = s.description;
    const std::string tex = texture_file(scratch);
    const std::uint32_t mapped = add_material(d, {0.8f, 0.8f, 0.8f});
    scene::Material& m = d.materials[mapped];
    m.maps[std::size_t(MapSlot::diffuse)].path = tex;
    m.maps[std::size_t(MapSlot::bump)].path = tex;
    m.maps[std::size_t(MapSlot::transparency)].path = tex;
    m.bump_scale = 1e6f; // a height field far steeper than the surface is wide
    Mesh& q = add_mesh(d, {{-2, -2, 0}, {2, -2, 0}, {2, 2, 0}, {-2, 2, 0}}, {{0, 1, 2}, {0, 2, 3}},
                       mapped);
    q.texcoords = {{0.5f, 0.5f}, {0.1f, 0.1f}, {0.2f, 0.2f}, {0.3f, 0.3f}};
    q.texcoord_indices = {{0, 0, 0}, {1, 2, 3}}; // one point; three collinear points
    // The sphere's default mapping pinches at its poles: the camera looks straight down at one.
    add_sphere(d, {0, 0, 1}, 0.5f, mapped);
    // Behind the quad, seen where the transparency map clears it.
    add_mesh(d, {{-9, -9, -1}, {9, -9, -1}, {9, 9, -1}, {-9, 9, -1}}, {{0, 1, 2}, {0, 2, 3}},
             add_material(d, {0.5f, 0.5f, 0.5f}));
    add_point_light(d, {1, 1, 5});
    set_camera(d, {0, 0, 4}, {0, 0, 0});
    s.min_lit_fraction = 0.99f;
    return s;
}

ExtremeScene zero_size_shapes() {
    ExtremeScene s{"zero_size_shapes",
                   "a sphere of radius 0, a cube of size 0, cylinders of radius 0 and height 0"};
    Description& d = s.description;
    const std::uint32_t grey = add_material(d, {0.7f, 0.7f, 0.7f});
    add_floor(d, 10, -1, grey);
    add_sphere(d, {0, 0, 0}, 0.0f, grey);
    add_box(d, {0.5f, 0, 0}, {0, 0, 0}, grey);
    add_box(d, {-0.5f, 0, 0}, {1, 0, 1}, grey); // flat: zero height
    const std::uint32_t c0 = add_shape(d, ShapeKind::cylinder, Affine::translate({1, 0, 0}), grey);
    d.shapes[c0].radius = 0;
    const std::uint32_t c1 = add_shape(d, ShapeKind::cylinder, Affine::translate({-1, 0, 0}), grey);
    d.shapes[c1].height = 0;
    add_point_light(d, {0, 0, 0}); // at the zero-radius sphere's centre
    add_point_light(d, {2, 4, 3});
    // Straight through the sphere's centre at the centre of the image.
    set_camera(d, {0, 0, 4}, {0, 0, 0});
    s.min_lit_fraction = 0.3f;
    return s;
}

ExtremeScene sphere_huge_around() {
    ExtremeScene s{"sphere_1e30_around",
                   "a sphere of radius 1e30 about the camera, a small sphere and a light inside"};
    Description& d = s.description;
    add_sphere(d, {0, 0, 0}, 1e30f, add_material(d, {0.5f, 0.6f, 0.7f}));
    add_sphere(d, {0, 0, 0}, 1.0f, add_material(d, {0.8f, 0.2f, 0.1f}));
    add_point_light(d, {3, 4, 5});
    set_camera(d, {0, 0, 5}, {0, 0, 0});
    // Mirror rays bouncing back from the big sphere see the small one from 1e30 away, where
    // its |f|^2 overflowed (NaN normals, before the per-ray rescaling of the sphere test).
    s.min_lit_fraction = 0.99f; // every ray ends on the inside of the big sphere
    return s;
}

ExtremeScene cylinders_extreme() {
    ExtremeScene s{"cylinders_1e30_1e-30",
                   "the camera inside a cylinder of radius and height 1e30, with a cylinder of "
                   "radius 1e-30, one of radius 1 and a light inside"};
    Description& d = s.description;
    const std::uint32_t huge = add_shape(d, ShapeKind::cylinder, Affine::translate({0, 0, 0}),
                                         add_material(d, {0.5f, 0.6f, 0.7f}));
    d.shapes[huge].radius = 1e30f, d.shapes[huge].height = 1e30f;
    const std::uint32_t red = add_material(d, {0.8f, 0.2f, 0.1f});
    // A thread 1e-30 thick and 3 long across the view: its r^2 underflows float.
    const std::uint32_t thin =
        add_shape(d, ShapeKind::cylinder, Affine::translate({0.5f, 0, 0}), red);
    d.shapes[thin].radius = 1e-30f, d.shapes[thin].height = 3.0f;
    const std::uint32_t one = add_shape(d, ShapeKind::cylinder, Affine::translate({-1, 0, 0}), red);
    d.shapes[one].radius = 1.0f, d.shapes[one].height = 2.0f;
    add_point_light(d, {3, 4, 5});
    set_camera(d, {0, 0.5f, 5}, {0, 0, 0});
    s.min_lit_fraction = 0.99f; // every ray ends on the inside of the big cylinder at the latest
    return s;
}

ExtremeScene sphere_huge_ground() {
    ExtremeScene s{"sphere_1e30_ground",
                   "a sphere of radius 1e30 whose top is the plane y = 0, seen from 2 above"};
    Description& d = s.description;
    add_sphere(d, {0, -1e30f, 0}, 1e30f, add_material(d, {0.5f, 0.6f, 0.7f}));
    add_sphere(d, {0, 0.5f, 0}, 0.5f, add_material(d, {0.8f, 0.2f, 0.1f}));
    add_point_light(d, {3, 4, 5});
    set_camera(d, {0, 2, 5}, {0, 0, 0});
    s.min_lit_fraction = 0.5f; // the ground fills the lower part of the view and the horizon
    return s;
}

ExtremeScene far_coordinates() {
    ExtremeScene s = scaled_coordinates(97);
    s.name = "coordinates_1e30";
    s.min_lit_fraction = 0.5f;
    return s;
}

ExtremeScene tiny_coordinates() {
    ExtremeScene s = scaled_coordinates(-103);
    s.name = "coordinates_1e-30";
    s.min_lit_fraction = 0.5f;
    return s;
}

ExtremeScene csg_coincident() {
    ExtremeScene s{"csg_coincident",
                   "A - B and A & B with B sharing faces of A, A + A, A - A, and the same with "
                   "closed meshes"};
    Description& d = s.description;
    const std::uint32_t grey = add_material(d, {0.7f, 0.7f, 0.7f});
    const std::uint32_t red = add_material(d, {0.8f, 0.2f, 0.1f});
    const std::uint32_t blue = add_material(d, {0.1f, 0.2f, 0.8f});
    add_floor(d, 10, -0.5f, grey);
    const float xs[4] = {-3, -1, 1, 3};
    for (int k = 0; k < 4; ++k) {
        const Vec3 c{xs[k], 0, 0};
        // B is A moved by half its side along x: their y and z faces lie in the same planes.
        const std::uint32_t a = add_box(d, c, {1, 1, 1}, red, true);
        const std::uint32_t b = add_box(d, c + Vec3{0.5f, 0, 0}, {1, 1, 1}, blue, true);
        const std::uint32_t a2 = add_box(d, c, {1, 1, 1}, blue, true); // A again
        const CsgOp ops[4] = {CsgOp::subtract, CsgOp::intersect, CsgOp::unite, CsgOp::subtract};
        const std::uint32_t right = k < 2 ? b : a2;
        TreeMaker t;
        t.op(
            ops[k], [&] { return t.shape(a); }, [&] { return t.shape(right); });
        add_tree(d, std::move(t));
    }
    // Closed meshes: a cube minus itself moved by half, and a cube united with itself.
    for (int k = 0; k < 2; ++k) {
        const Vec3 c{k == 0 ? -2.0f : 2.0f, 1.5f, 0};
        add_cube_mesh(d, c, 0.5f, red);
        const auto a = std::uint32_t(d.meshes.size() - 1);
        add_cube_mesh(d, k == 0 ? c + Vec3{0.5f, 0, 0} : c, 0.5f, blue);
        const auto b = std::uint32_t(d.meshes.size() - 1);
        TreeMaker t;
        t.op(
            k == 0 ? CsgOp::subtract : CsgOp::unite, [&] { return t.mesh(a); },
            [&] { return t.mesh(b); });
        add_tree(d, std::move(t));
    }
    add_point_light(d, {2, 5, 6});
    set_camera(d, {0, 2, 7}, {0, 0.5f, 0});
    s.min_lit_fraction = 0.5f;
    return s;
}

ExtremeScene csg_deep() {
    ExtremeScene s{"csg_deep_200",
                   "a CSG tree 200 operators deep: spheres along a helix, united, subtracted "
                   "and intersected in turn"};
    Description& d = s.description;
    const std::uint32_t grey = add_material(d, {0.7f, 0.7f, 0.7f});
    const std::uint32_t red = add_material(d, {0.8f, 0.2f, 0.1f});
    add_floor(d, 10, -2, grey);
    constexpr int kDepth = 200;
    std::vector<std::uint32_t> leaves;
    for (int i = 0; i <= kDepth; ++i) {
        const float a = 0.25f * float(i), h = -1.5f + 3.0f * float(i) / kDepth;
        leaves.push_back(add_sphere(d, {1.2f * std::cos(a), h, 1.2f * std::sin(a)},
                                    i % 4 == 3 ? 0.2f : 0.35f, red, true));
    }
    // Left-deep: op_i(op_{i-1}(...), leaf_i); every fourth a subtraction, every 50th an
    // intersection with a big sphere that holds everything (so nothing is lost).
    const std::uint32_t all = add_sphere(d, {0, 0, 0}, 5.0f, red, true);
    TreeMaker t;
    const std::function<int(int)> chain = [&](int i) -> int {
        if (i == 0) return t.shape(leaves[0]);
        const CsgOp o = i % 50 == 0  ? CsgOp::intersect
                        : i % 4 == 3 ? CsgOp::subtract
                                     : CsgOp::unite;
        return t.op(
            o, [&] { return chain(i - 1); },
            [&] { return t.shape(o == CsgOp::intersect ? all : leaves[std::size_t(i)]); });
    };
    chain(kDepth);
    add_tree(d, std::move(t));
    add_point_light(d, {3, 5, 6});
    set_camera(d, {0, 0, 7}, {0, 0, 0});
    s.min_lit_fraction = 0.5f;
    return s;
}

ExtremeScene area_light_zero() {
    ExtremeScene s{"area_light_zero",
                   "area lights of zero area: a zero edge, parallel edges, a single point"};
    Description& d = s.description;
    add_floor(d, 10, 0, add_material(d, {0.7f, 0.7f, 0.7f}));
    add_sphere(d, {0, 1, 0}, 1.0f, add_material(d, {0.8f, 0.2f, 0.1f}));
    add_area_light(d, {-1, 4, -1}, {2, 0, 0}, {0, 0, 0});
    add_area_light(d, {-1, 4, 1}, {2, 0, 0}, {-4, 0, 0});
    add_area_light(d, {1, 4, 1}, {0, 0, 0}, {0, 0, 0});
    set_camera(d, {0, 3, 6}, {0, 0.5f, 0});
    s.min_lit_fraction = 0.5f;
    return s;
}

ExtremeScene area_light_huge() {
    ExtremeScene s{"area_light_huge",
                   "an area light 1e20 on a side (its area overflows float) over a small scene"};
    Description& d = s.description;
    add_floor(d, 10, 0, add_material(d, {0.7f, 0.7f, 0.7f}));
    add_sphere(d, {0, 1, 0}, 1.0f, add_material(d, {0.8f, 0.2f, 0.1f}));
    // Facing down (edge_u x edge_v along -y), centred over the scene.
    add_area_light(d, {-5e19f, 10, -5e19f}, {0, 0, 1e20f}, {1e20f, 0, 0});
    add_point_light(d, {3, 5, 6});
    set_camera(d, {0, 3, 6}, {0, 0.5f, 0});
    s.min_lit_fraction = 0.5f;
    return s;
}

/// Transparent solids over a floor: a sphere, a cube overlapping it, a die.
ExtremeScene transparent(std::string name, std::string what, float transparency, float ior) {
    ExtremeScene s{std::move(name), std::move(what)};
    Description& d = s.description;
    add_floor(d, 10, -1, add_material(d, {0.7f, 0.7f, 0.7f}));
    const std::uint32_t glass = add_material(d, {0.2f, 0.3f, 0.3f}, transparency, ior);
    add_sphere(d, {-1, 0, 0}, 0.8f, glass);
    add_box(d, {-0.3f, 0, 0}, {0.8f, 0.8f, 0.8f}, glass); // overlaps the sphere
    scene::DieOptions die;
    die.transparency = transparency;
    die.ior = ior;
    die.placement = Affine::translate({1.2f, 0, 0});
    add_die(d, die);
    add_point_light(d, {2, 5, 4});
    set_camera(d, {0, 1, 5}, {0, 0, 0});
    s.min_lit_fraction = 0.5f;
    return s;
}

ExtremeScene thousand_lights() {
    ExtremeScene s{"lights_1000", "1000 point lights on a sphere around a floor and a sphere"};
    Description& d = s.description;
    // No ambient colour: whatever is bright was lit by the lights.
    const std::uint32_t grey = add_material(d, {0.7f, 0.7f, 0.7f});
    d.materials[grey].ambient = {0, 0, 0};
    add_floor(d, 10, -1, grey);
    add_sphere(d, {0, 0, 0}, 1.0f, grey);
    // A Fibonacci sphere of radius 8: the upper half sees the floor.
    for (int i = 0; i < 1000; ++i) {
        const float z = 1.0f - 2.0f * (float(i) + 0.5f) / 1000.0f, r = std::sqrt(1.0f - z * z);
        const float phi = 2.39996323f * float(i);
        add_point_light(d, Vec3{r * std::cos(phi), z, r * std::sin(phi)} * 8.0f, 0.002f);
    }
    set_camera(d, {0, 1, 5}, {0, 0, 0});
    s.min_lit_fraction = 0.5f;
    return s;
}

ExtremeScene extreme_lights() {
    ExtremeScene s{"extreme_lights",
                   "a light of intensity 1e30, a light on the floor, a spot of cut-off 0 and "
                   "drop-off 1, a directional light along the floor"};
    Description& d = s.description;
    add_floor(d, 10, 0, add_material(d, {0.7f, 0.7f, 0.7f}));
    add_sphere(d, {0, 1, 0}, 1.0f, add_material(d, {0.8f, 0.2f, 0.1f}));
    add_point_light(d, {4, 6, 4}, 1e30f);
    add_point_light(d, {-2, 0, 1}); // in the floor's plane
    scene::Light spot;
    spot.kind = LightKind::spot;
    spot.position = {0, 5, 0};
    spot.direction = {0, -1, 0};
    spot.cut_off_angle = 0;
    spot.drop_off_rate = 1;
    d.lights.push_back(spot);
    scene::Light sun;
    sun.kind = LightKind::directional;
    sun.direction = {1, 0, 0}; // grazing the floor
    d.lights.push_back(sun);
    set_camera(d, {0, 3, 6}, {0, 0.5f, 0});
    s.min_lit_fraction = 0.5f;
    return s;
}

ExtremeScene wide_camera() {
    ExtremeScene s{"camera_fov_179",
                   "a camera 179.99 degrees wide, looking straight down at a floor"};
    Description& d = s.description;
    // Wide enough to fill the view: the outer pixels' rays run 1 in 15000 below the horizon.
    add_floor(d, 1e6f, 0, add_material(d, {0.7f, 0.7f, 0.7f}));
    add_sphere(d, {0, 0.5f, 0}, 0.5f, add_material(d, {0.8f, 0.2f, 0.1f}));
    add_point_light(d, {1, 5, 1});
    set_camera(d, {0, 2, 0}, {0, 0, 0}, {0, 0, -1}, 3.1414f);
    s.min_lit_fraction = 0.9f;
    return s;
}

ExtremeScene camera_in_sphere() {
    ExtremeScene s{"camera_inside_sphere", "the camera at the centre of an opaque sphere"};
    Description& d = s.description;
    add_floor(d, 10, -3, add_material(d, {0.7f, 0.7f, 0.7f}));
    add_sphere(d, {0, 0, 0}, 2.0f, add_material(d, {0.8f, 0.2f, 0.1f}));
    add_point_light(d, {3, 5, 6});
    set_camera(d, {0, 0, 0}, {0, 0, -1});
    s.min_lit_fraction = 0.99f; // every ray sees the inside, lit by the ambient term
    return s;
}

ExtremeScene camera_in_die() {
    ExtremeScene s{"camera_inside_die", "the camera inside a transparent CSG die and inside an "
                                        "opaque cube minus a sphere"};
    Description& d = s.description;
    add_floor(d, 10, -3, add_material(d, {0.7f, 0.7f, 0.7f}));
    scene::DieOptions die;
    die.size = 3.0f, die.edge_radius = 0.4f, die.pip_radius = 0.25f, die.pip_spacing = 0.7f;
    add_die(d, die); // centred on the origin: the camera sits in its plastic
    add_point_light(d, {3, 5, 6});
    set_camera(d, {0.1f, 0.05f, 0.2f}, {0, 0, -1});
    s.min_lit_fraction = 0.99f; // every ray leaves through the die's inside
    return s;
}

ExtremeScene camera_in_csg() {
    ExtremeScene s{"camera_inside_csg",
                   "the camera inside the solid part of an opaque cube minus a sphere"};
    Description& d = s.description;
    const std::uint32_t red = add_material(d, {0.8f, 0.2f, 0.1f});
    const std::uint32_t cube = add_box(d, {0, 0, 0}, {4, 4, 4}, red, true);
    const std::uint32_t hole = add_sphere(d, {0, 0, 0}, 1.0f, red, true);
    TreeMaker t;
    t.op(
        CsgOp::subtract, [&] { return t.shape(cube); }, [&] { return t.shape(hole); });
    add_tree(d, std::move(t));
    add_point_light(d, {0, 0, 0}); // in the hole
    set_camera(d, {0, 0, 1.5f}, {0, 0, 0});
    s.min_lit_fraction = 0.99f;
    return s;
}

} // namespace

ExtremeScene scaled_coordinates(int exponent) {
    const float scale = std::ldexp(1.0f, exponent);
    ExtremeScene s{"coordinates_2^" + std::to_string(exponent),
                   "a floor, a sphere and a cube of size 2^" + std::to_string(exponent) +
                       " around 10 times that on each axis, camera and light at that scale"};
    Description& d = s.description;
    const std::uint32_t grey = add_material(d, {0.7f, 0.7f, 0.7f});
    const std::uint32_t red = add_material(d, {0.8f, 0.2f, 0.1f});
    // Every coordinate and size a small integer (or half one) times the scale: exact, so the
    // scene is the scale-1 one to the bit, only its exponents moved.
    const auto at = [&](float x, float y, float z) { return Vec3{x + 10, y + 10, z + 10} * scale; };
    add_mesh(d, {at(-4, -1, -4), at(-4, -1, 4), at(4, -1, 4), at(4, -1, -4)},
             {{0, 1, 2}, {0, 2, 3}}, grey);
    add_sphere(d, at(-1, 0, 0), scale, red);
    add_box(d, at(1.25f, 0, 0), Vec3{1.5f, 1.5f, 1.5f} * scale, red);
    // A point light has no falloff in pips: the scaled scene is lit as the scale-1 one.
    add_point_light(d, at(2, 4, 3));
    set_camera(d, at(0, 1, 5), at(0, 0, 0));
    return s;
}

std::vector<ExtremeScene> extreme_scenes(const std::filesystem::path& scratch) {
    std::vector<ExtremeScene> out;
    out.push_back(degenerate_triangles());
    out.push_back(extreme_normals());
    out.push_back(degenerate_uvs(scratch));
    out.push_back(zero_size_shapes());
    out.push_back(sphere_huge_around());
    out.push_back(sphere_huge_ground());
    out.push_back(cylinders_extreme());
    out.push_back(far_coordinates());
    out.push_back(tiny_coordinates());
    out.push_back(csg_coincident());
    out.push_back(csg_deep());
    out.push_back(area_light_zero());
    out.push_back(area_light_huge());
    out.push_back(transparent("ior_1", "transparent solids of ior 1 (no bending)", 0.8f, 1.0f));
    out.push_back(transparent("ior_10", "transparent solids of ior 10 (mostly total reflection)",
                              0.8f, 10.0f));
    out.push_back(transparent("transparency_1", "fully clear solids, overlapping", 1.0f, 1.5f));
    out.push_back(thousand_lights());
    out.push_back(extreme_lights());
    out.push_back(wide_camera());
    out.push_back(camera_in_sphere());
    out.push_back(camera_in_die());
    out.push_back(camera_in_csg());
    for (ExtremeScene& s : out) s.description.source = "extreme:" + s.name;
    return out;
}

float lit_fraction(const std::vector<float>& rgb) {
    std::size_t lit = 0;
    for (std::size_t i = 0; i + 2 < rgb.size(); i += 3)
        if (rgb[i] > 0 || rgb[i + 1] > 0 || rgb[i + 2] > 0) ++lit;
    return rgb.empty() ? 0.0f : float(lit) / float(rgb.size() / 3);
}

} // namespace pips::test
