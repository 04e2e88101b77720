// scene/iv_write.h: a Description written as .iv + .csg and read back by scene/load is the
// same, field by field, with exact floats.

#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "core/error.h"
#include "core/image/image_io.h"
#include "scene/compile.h"
#include "scene/iv_write.h"
#include "scene/load.h"

#include "catch2/catch.hpp"

namespace fs = std::filesystem;
namespace pips::scene {

namespace {

/// A small grey image where a scene names a texture (the renderer reads its maps).
void tiny_png(const fs::path& path) {
    fs::create_directories(path.parent_path());
    Image img(4, 4);
    for (float& v : img.rgb) v = 0.5f;
    write_png(img, path.string());
}

fs::path dir() {
    const fs::path d = fs::path(PIPS_TEST_TMP) / ("iv_write." + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
}

bool same(const Vec3& a, const Vec3& b) {
    return a.x == b.x && a.y == b.y && a.z == b.z;
}

bool same(const Affine& a, const Affine& b) {
    return same(a.cx, b.cx) && same(a.cy, b.cy) && same(a.cz, b.cz) && same(a.p, b.p);
}

void check_material(const Material& a, const Material& b) {
    INFO("material " << a.name << " / " << b.name);
    CHECK(a.name == b.name);
    CHECK(same(a.ambient, b.ambient));
    CHECK(same(a.diffuse, b.diffuse));
    CHECK(same(a.specular, b.specular));
    CHECK(same(a.emissive, b.emissive));
    CHECK(a.shininess == b.shininess);
    CHECK(a.transparency == b.transparency);
    CHECK(a.index_of_refraction == b.index_of_refraction);
    CHECK(a.bump_scale == b.bump_scale);
    CHECK(same(a.reflectivity, b.reflectivity));
    for (int s = 0; s < kMapSlots; ++s) {
        INFO("slot " << to_string(MapSlot(s)));
        CHECK(a.maps[std::size_t(s)] == b.maps[std::size_t(s)]);
    }
}

Material material(const std::string& name, const Vec3& diffuse) {
    Material m;
    m.name = name;
    m.diffuse = diffuse;
    m.ambient = {0.125f, 0.25f, 0.0625f};
    m.specular = {0.3f, 0.3f, 0.3f};
    m.reflectivity = m.specular;
    m.emissive = {0.01f, 0.02f, 0.03f};
    m.shininess = 0.7f;
    m.transparency = 0.1f;
    return m;
}

/// One of everything the writer handles, with names already carrying their flags (as the
/// reader names things), and vertices numbered in order of first use.
Description sample(const fs::path& tex_dir) {
    Description d;
    const std::string wood = (tex_dir / "wood.png").lexically_normal().string();
    const std::string marks = (tex_dir / "marks.png").lexically_normal().string();
    // 0, 1: the floor, two values of one textured material (modulated, clamped in s).
    for (const Vec3& c : {Vec3{0.8f, 0.6f, 0.4f}, Vec3{0.1f, 0.2f, 0.3f}}) {
        Material m = material("floor_difftexmode", c);
        TextureMap& map = m.maps[std::size_t(MapSlot::diffuse)];
        map.path = wood;
        map.mode = MapMode::modulate;
        map.wrap_s = Wrap::clamp;
        d.materials.push_back(m);
    }
    // 2: a glass ball with its own ior and a grey mirror weight.
    Material glass = material("ball_ior1p33_refl0p25", {0.9f, 0.9f, 1.0f});
    glass.index_of_refraction = 1.33f;
    glass.reflectivity = {0.25f, 0.25f, 0.25f};
    d.materials.push_back(glass);
    // 3, 4, 5: the can's sides, top and bottom.
    d.materials.push_back(material("can", {0.7f, 0.7f, 0.1f}));
    d.materials.push_back(material("can", {0.1f, 0.7f, 0.1f}));
    d.materials.push_back(material("can", {0.1f, 0.1f, 0.7f}));
    // 6: the box; 7: the CSG sheet with a bump map; 8: the ball that clips it.
    d.materials.push_back(material("box", {0.5f, 0.5f, 0.5f}));
    Material sheet = material("sheet_bumpmap_useCSG_bumpscale0p0015", {1, 1, 1});
    sheet.maps[std::size_t(MapSlot::bump)].path = marks;
    sheet.bump_scale = 0.0015f; // written as the bumpscale flag
    d.materials.push_back(sheet);
    d.materials.push_back(material("clip_useCSG", {0, 1, 0}));

    Mesh floor;
    floor.name = "floor_difftexmode";
    floor.positions = {{-3, -3, 0}, {3, -3, 0}, {3, 3, 0.125f}, {-3, 3, 0}};
    floor.triangles = {{0, 1, 2}, {0, 2, 3}};
    const Vec3 tilted = stable_unit({0.1f, -0.2f, 0.97f});
    floor.normals = {{0, 0, 1}, tilted};
    floor.normal_indices = {{0, 0, 1}, {0, 1, 0}};
    floor.texcoords = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    floor.texcoord_indices = {{0, 1, 2}, {0, 2, 3}};
    floor.triangle_materials = {0, 1};
    d.meshes.push_back(floor);

    Mesh sheet_mesh;
    sheet_mesh.name = "sheet_bumpmap_useCSG_bumpscale0p0015";
    sheet_mesh.positions = {{-1, -1, 1}, {1, -1, 1}, {1, 1, 1}, {-1, 1, 1}};
    sheet_mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
    sheet_mesh.texcoords = {{0, 0}, {0.5f, 0}, {0.5f, 0.25f}, {0, 0.25f}};
    sheet_mesh.texcoord_indices = {{0, 1, 2}, {0, 2, 3}};
    sheet_mesh.triangle_materials = {7, 7};
    sheet_mesh.csg_operand = true;
    d.meshes.push_back(sheet_mesh);

    Shape ball;
    ball.kind = ShapeKind::sphere;
    ball.name = "ball_ior1p33_refl0p25";
    ball.object_to_world = Affine::translate({1.1f, -0.3f, 0.7f}) *
                           Affine::rotate({0.3f, 0.4f, 0.5f}, 0.7f) *
                           Affine::scale({1, 1.5f, 0.8f});
    ball.radius = 0.75f;
    ball.part_materials.fill(2);
    ball.uv = {2, 0, 0.5f, 0, 3, -0.25f};
    d.shapes.push_back(ball);

    Shape can;
    can.kind = ShapeKind::cylinder;
    can.name = "can";
    can.object_to_world = Affine::translate({-2, 0.5f, 0.625f});
    can.radius = 0.5f;
    can.height = 1.25f;
    can.cylinder_parts = kCylinderSides | kCylinderTop;
    can.part_materials = {3, 4, 5, 3, 3, 3};
    d.shapes.push_back(can);

    Shape box;
    box.kind = ShapeKind::cube;
    box.name = "box";
    box.object_to_world = Affine::rotate({0, 0, 1}, 0.3f) * Affine::translate({2, 2, 0.5f});
    box.size = {1, 2, 3};
    box.part_materials.fill(6);
    d.shapes.push_back(box);

    Shape clip;
    clip.kind = ShapeKind::sphere;
    clip.name = "clip_useCSG";
    clip.object_to_world = Affine::translate({0, 0, 1});
    clip.radius = 0.9f;
    clip.part_materials.fill(8);
    clip.csg_operand = true;
    d.shapes.push_back(clip);

    CsgTree tree;
    tree.name = "roundSheet";
    CsgNode root;
    root.op = CsgOp::intersect;
    root.left = 1, root.right = 2;
    CsgNode a, b;
    a.operand = {ShapeRef::Kind::mesh, 1};
    b.operand = {ShapeRef::Kind::shape, 3};
    tree.nodes = {root, a, b};
    d.csg_trees.push_back(tree);

    Light point;
    point.kind = LightKind::point;
    point.name = "key";
    point.position = {1.5f, 2.25f, 3.1f};
    point.colour = {1, 0.5f, 0.25f};
    point.intensity = 0.75f;
    d.lights.push_back(point);
    Light sun;
    sun.kind = LightKind::directional;
    sun.name = "sun";
    sun.direction = stable_unit({0.3f, -0.2f, -1});
    sun.intensity = 0.4f;
    d.lights.push_back(sun);
    Light spot;
    spot.kind = LightKind::spot;
    spot.name = "spot";
    spot.position = {0, 5, 0.3f};
    spot.direction = {0, -1, 0};
    spot.cut_off_angle = 0.3f;
    spot.drop_off_rate = 0.5f;
    d.lights.push_back(spot);
    Light area;
    area.kind = LightKind::area;
    area.name = "lamp_arealight";
    area.corner = {-1, -1, 4};
    area.edge_u = {2, 0, 0};
    area.edge_v = {0, 1.5f, 0.25f};
    area.colour = {2, 1.5f, 1};
    area.intensity = 1;
    d.lights.push_back(area);

    Camera cam;
    cam.position = {0.5f, -6, 3};
    cam.forward = stable_unit({0, 0.6f, -0.8f});
    cam.up = stable_unit({0, 0.8f, 0.6f});
    cam.height_angle = 0.6f;
    cam.aspect_ratio = 1.3333334f;
    cam.near_distance = 0.1f;
    cam.far_distance = 100;
    cam.focal_distance = 6.5f;
    d.camera = cam;
    return d;
}

void check_same(const Description& a, const Description& b) {
    REQUIRE(a.meshes.size() == b.meshes.size());
    for (std::size_t i = 0; i < a.meshes.size(); ++i) {
        const Mesh &x = a.meshes[i], &y = b.meshes[i];
        INFO("mesh " << i << " " << x.name);
        CHECK(x.name == y.name);
        CHECK(x.solid == y.solid);
        CHECK(x.csg_operand == y.csg_operand);
        REQUIRE(x.positions.size() == y.positions.size());
        for (std::size_t k = 0; k < x.positions.size(); ++k)
            CHECK(same(x.positions[k], y.positions[k]));
        CHECK(x.triangles == y.triangles);
        REQUIRE(x.normals.size() == y.normals.size());
        for (std::size_t k = 0; k < x.normals.size(); ++k) CHECK(same(x.normals[k], y.normals[k]));
        CHECK(x.normal_indices == y.normal_indices);
        CHECK(x.texcoords == y.texcoords);
        CHECK(x.texcoord_indices == y.texcoord_indices);
        REQUIRE(x.triangle_materials.size() == y.triangle_materials.size());
        for (std::size_t k = 0; k < x.triangle_materials.size(); ++k)
            check_material(a.materials[x.triangle_materials[k]],
                           b.materials[y.triangle_materials[k]]);
    }
    REQUIRE(a.shapes.size() == b.shapes.size());
    for (std::size_t i = 0; i < a.shapes.size(); ++i) {
        const Shape &x = a.shapes[i], &y = b.shapes[i];
        INFO("shape " << i << " " << x.name);
        CHECK(x.kind == y.kind);
        CHECK(x.name == y.name);
        CHECK(same(x.object_to_world, y.object_to_world));
        CHECK(x.radius == y.radius);
        CHECK(x.height == y.height);
        CHECK(same(x.size, y.size));
        CHECK(x.cylinder_parts == y.cylinder_parts);
        CHECK(x.uv == y.uv);
        CHECK(x.csg_operand == y.csg_operand);
        for (std::size_t k = 0; k < 6; ++k)
            check_material(a.materials[x.part_materials[k]], b.materials[y.part_materials[k]]);
    }
    REQUIRE(a.csg_trees.size() == b.csg_trees.size());
    for (std::size_t i = 0; i < a.csg_trees.size(); ++i) {
        const CsgTree &x = a.csg_trees[i], &y = b.csg_trees[i];
        CHECK(x.name == y.name);
        REQUIRE(x.nodes.size() == y.nodes.size());
        for (std::size_t k = 0; k < x.nodes.size(); ++k) {
            CHECK(x.nodes[k].op == y.nodes[k].op);
            CHECK(x.nodes[k].left == y.nodes[k].left);
            CHECK(x.nodes[k].right == y.nodes[k].right);
            if (x.nodes[k].op == CsgOp::leaf) CHECK(x.nodes[k].operand == y.nodes[k].operand);
        }
    }
    REQUIRE(a.lights.size() == b.lights.size());
    for (std::size_t i = 0; i < a.lights.size(); ++i) {
        const Light &x = a.lights[i], &y = b.lights[i];
        INFO("light " << i << " " << x.name);
        CHECK(x.kind == y.kind);
        CHECK(x.name == y.name);
        CHECK(same(x.colour * x.intensity, y.colour * y.intensity));
        if (x.kind == LightKind::area) {
            CHECK(same(x.corner, y.corner));
            CHECK(same(x.edge_u, y.edge_u));
            CHECK(same(x.edge_v, y.edge_v));
            continue;
        }
        CHECK(same(x.colour, y.colour));
        CHECK(x.intensity == y.intensity);
        if (x.kind != LightKind::directional) CHECK(same(x.position, y.position));
        if (x.kind != LightKind::point) CHECK(same(x.direction, y.direction));
        if (x.kind == LightKind::spot) {
            CHECK(x.cut_off_angle == y.cut_off_angle);
            CHECK(x.drop_off_rate == y.drop_off_rate);
        }
    }
    REQUIRE(a.camera.has_value() == b.camera.has_value());
    if (a.camera) {
        const Camera &x = *a.camera, &y = *b.camera;
        CHECK(same(x.position, y.position));
        CHECK(same(x.forward, y.forward));
        CHECK(same(x.up, y.up));
        CHECK(x.height_angle == y.height_angle);
        CHECK(x.aspect_ratio == y.aspect_ratio);
        CHECK(x.near_distance == y.near_distance);
        CHECK(x.far_distance == y.far_distance);
        CHECK(x.focal_distance == y.focal_distance);
    }
}

} // namespace

TEST_CASE("a written scene reads back the same, field by field", "[iv_write]") {
    const fs::path d = dir() / "all";
    fs::create_directories(d);
    const Description original = sample(d / "tex");
    tiny_png(d / "tex" / "wood.png");
    tiny_png(d / "tex" / "marks.png");
    const fs::path iv = d / "scene.iv";
    save_scene(original, iv);
    REQUIRE(fs::exists(csg_path_for(iv)));
    std::vector<Warning> warnings;
    const Description back = load_scene(iv, {}, [&](const Warning& w) { warnings.push_back(w); });
    for (const Warning& w : warnings) UNSCOPED_INFO(w.message);
    CHECK(warnings.empty());
    check_same(original, back);
    // The texture names are written relative to the scene.
    const std::string text = read_file_bytes(iv);
    CHECK(text.find("\"tex/wood.png\"") != std::string::npos);
    CHECK(text.find("\"tex/marks.png\"") != std::string::npos);

    // And the same World comes out of both.
    const World a = compile_scene(original), b = compile_scene(back);
    CHECK(a.geometry.triangle_count() == b.geometry.triangle_count());
    CHECK(a.geometry.shape_count() == b.geometry.shape_count());
    CHECK(a.materials.size() >= 1);
    CHECK(a.lights.size() == b.lights.size());
    const Ray down{{0, 0, 5}, {0, 0, -1}, 0.0f, kInf};
    const Hit ha = a.geometry.intersect1(down), hb = b.geometry.intersect1(down);
    CHECK(ha.t == hb.t);
    CHECK(ha.kind == hb.kind);

    // Written again, the text is the same: the writer is a fixed point of read + write.
    CHECK(write_iv(back, d).iv == write_iv(original, d).iv);
    CHECK(write_iv(back, d).csg == write_iv(original, d).csg);
}

TEST_CASE("the writer adds the flags the data needs and drops those it contradicts", "[iv_write]") {
    Description d;
    Material m;
    m.name = "thing_useCSG_difftex";
    m.index_of_refraction = 2.25f;
    d.materials.push_back(m);
    Shape s;
    s.name = "thing_useCSG_difftex"; // not an operand, and has no map
    s.part_materials.fill(0);
    d.shapes.push_back(s);
    Shape unnamed = s;
    unnamed.name = "";
    d.shapes.push_back(unnamed);
    const fs::path iv = dir() / "flags.iv";
    save_scene(d, iv);
    const Description back = load_scene(iv);
    REQUIRE(back.shapes.size() == 2);
    CHECK(back.shapes[0].name == "thing_ior2p25");
    CHECK(back.shapes[1].name == "thing_ior2p25"); // its material's name
    CHECK(!back.shapes[0].csg_operand);
    CHECK(back.materials[back.shapes[0].part_materials[0]].index_of_refraction == 2.25f);
    CHECK(back.csg_trees.empty());
}

TEST_CASE("a stale .csg file beside the scene is emptied", "[iv_write]") {
    const fs::path iv = dir() / "stale.iv";
    std::ofstream(csg_path_for(iv)) << "old = + a_useCSG b_useCSG\n";
    Description d;
    Shape s;
    d.shapes.push_back(s);
    d.materials.push_back({});
    save_scene(d, iv);
    CHECK_NOTHROW(load_scene(iv));
}

TEST_CASE("what the format cannot say is an error, not a silent change", "[iv_write]") {
    Description d;
    Material a, b;
    a.name = b.name = "mix";
    b.maps[std::size_t(MapSlot::diffuse)].path = "x.png";
    d.materials = {a, b};
    Mesh m;
    m.name = "mix";
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    m.triangles = {{0, 1, 2}, {0, 2, 1}};
    m.triangle_materials = {0, 1};
    d.meshes.push_back(m);
    CHECK_THROWS_AS(write_iv(d), Error);

    Description e;
    e.materials.push_back({});
    e.materials[0].reflectivity = {0.1f, 0.2f, 0.3f};
    Shape s;
    e.shapes.push_back(s);
    CHECK_THROWS_AS(write_iv(e), Error);

    Description f;
    f.materials.push_back({});
    Shape op;
    op.csg_operand = true; // an operand no tree uses
    f.shapes.push_back(op);
    CHECK_THROWS_AS(write_iv(f), Error);
}

TEST_CASE("flag numbers are the shortest that read back exactly", "[iv_write]") {
    CHECK(name_flag_number(1.5f) == "1p5");
    CHECK(name_flag_number(2.0f) == "2");
    CHECK(name_flag_number(0.1f) == "0p1");
    CHECK(name_flag_number(1.33f) == "1p33");
    const Vec3 u = stable_unit({0.3f, -0.2f, -1});
    const Vec3 again = u / length(u);
    CHECK(again.x == u.x);
    CHECK(again.y == u.y);
    CHECK(again.z == u.z);
}

} // namespace pips::scene
