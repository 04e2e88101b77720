// scene/face_set.h: polygons to triangles, bindings, normals, texture coordinates and range
// errors, through the whole reader (the face set needs its traversal state).

#include <cmath>

#include "scene/face_set.h"
#include "tests/support/scene_text.h"

#include "catch2/catch.hpp"

using namespace pips;
using namespace pips::scene;
using pips::test::read_scene;
using pips::test::scene_error;

namespace {

const char* kSquare = "Coordinate3 { point [ 0 0 0, 1 0 0, 1 1 0, 0 1 0, 2 0 0, 2 1 0 ] }\n";

bool near(const Vec3& a, const Vec3& b, float eps = 1e-6f) {
    return length(a - b) <= eps;
}

using Tri = std::array<std::uint32_t, 3>;

/// 'r', 'g' or 'b' for the pure colours of the material tests, '?' otherwise.
char rgb(const Vec3& c) {
    if (c.x == 1 && c.y == 0 && c.z == 0) return 'r';
    if (c.x == 0 && c.y == 1 && c.z == 0) return 'g';
    if (c.x == 0 && c.y == 0 && c.z == 1) return 'b';
    return '?';
}

} // namespace

TEST_CASE("convex polygons are fans from their first vertex; -1 ends a polygon", "[iv][mesh]") {
    const Description d = read_scene(std::string(kSquare) +
                                     "IndexedFaceSet { coordIndex [ 0, 1, 2, 3, -1, 1, 4, 5, 2 ] "
                                     "}");
    REQUIRE(d.meshes.size() == 1);
    const Mesh& m = d.meshes[0];
    REQUIRE(m.triangles.size() == 4);
    // Positions are renumbered in order of first use: 0 1 2 3 4 5 stay, here.
    CHECK(m.triangles[0] == Tri{0, 1, 2});
    CHECK(m.triangles[1] == Tri{0, 2, 3});
    CHECK(m.triangles[2] == Tri{1, 4, 5});
    CHECK(m.triangles[3] == Tri{1, 5, 2});
    CHECK(m.positions.size() == 6);
    CHECK(near(m.positions[4], {2, 0, 0}));
    CHECK(m.normals.empty());
    CHECK(m.texcoords.empty());
    CHECK(m.triangle_materials == std::vector<std::uint32_t>{0, 0, 0, 0});
    CHECK_FALSE(m.solid);
    CHECK(d.triangle_count() == 4);
}

TEST_CASE("only the points a face set uses are kept, in world space", "[iv][mesh]") {
    const Description d =
        read_scene(std::string(kSquare) + "Translation { translation 10 0 0 }\n"
                                          "IndexedFaceSet { coordIndex [ 5, 4, 2 ] }");
    const Mesh& m = d.meshes[0];
    REQUIRE(m.positions.size() == 3);
    CHECK(m.triangles[0] == Tri{0, 1, 2});
    CHECK(near(m.positions[0], {12, 1, 0}));
    CHECK(near(m.positions[1], {12, 0, 0}));
    CHECK(near(m.positions[2], {11, 1, 0}));
    CHECK(m.pos.line == 4);
}

TEST_CASE("FaceSet takes numVertices consecutive points from startIndex", "[iv][mesh]") {
    const Description d =
        read_scene(std::string(kSquare) + "FaceSet { startIndex 1 numVertices [ 3, -1 ] }");
    const Mesh& m = d.meshes[0];
    // Faces (1 2 3) and the rest (4 5): the second has 2 vertices and is left out.
    REQUIRE(m.triangles.size() == 1);
    CHECK(near(m.positions[m.triangles[0][0]], {1, 0, 0}));
    CHECK(near(m.positions[m.triangles[0][2]], {0, 1, 0}));
    CHECK(d.stats.degenerate_faces == 1);
    const Description all = read_scene(std::string(kSquare) + "FaceSet { }");
    CHECK(all.meshes[0].triangles.size() == 4);
    CHECK(scene_error(std::string(kSquare) + "FaceSet { numVertices [ 4, 4 ] }") ==
          "t.iv:3:23: numVertices asks for coordinates up to 7 (face 1), out of range: the "
          "Coordinate3 at 2:1 has 6 points (0..5)");
    CHECK(scene_error(std::string(kSquare) + "FaceSet { numVertices [ -1, 3 ] }") ==
          "t.iv:3:23: numVertices[0] = -1 (the rest of the coordinates) must be the last entry");
    CHECK(scene_error(std::string(kSquare) + "FaceSet { startIndex 7 }") ==
          "t.iv:3:22: FaceSet startIndex 7 is out of range: the Coordinate3 at 2:1 has 6 points "
          "(0..5)");
}

TEST_CASE("out-of-range coordIndex names the index and the valid range", "[iv][mesh]") {
    CHECK(scene_error(std::string(kSquare) + "IndexedFaceSet { coordIndex [ 0, 1, 6 ] }") ==
          "t.iv:3:29: coordIndex[2] = 6 is out of range: the Coordinate3 at 2:1 has 6 points "
          "(0..5)");
    CHECK(scene_error(std::string(kSquare) + "IndexedFaceSet { coordIndex [ 0, 1, 2, -2 ] }") ==
          "t.iv:3:29: coordIndex[3] = -2 is out of range: the Coordinate3 at 2:1 has 6 points "
          "(0..5); -1 is the only negative index (it ends a face)");
    CHECK(scene_error("IndexedFaceSet { coordIndex [ 0, 1, 2 ] }") ==
          "t.iv:2:29: coordIndex[0] = 0 is out of range: no Coordinate3 is in effect");
}

TEST_CASE("material bindings: OVERALL, PER_FACE, PER_FACE_INDEXED, PER_VERTEX(_INDEXED)",
          "[iv][mesh]") {
    const std::string mat =
        "Material { diffuseColor [ 1 0 0, 0 1 0, 0 0 1 ] ambientColor [ 0.1 0.1 0.1 ] }\n";
    const std::string faces = "IndexedFaceSet { coordIndex [ 0, 1, 2, 3, -1, 1, 4, 5, -1, 2, 1, "
                              "5 ] materialIndex [ 2, 0, 1 ] }";
    auto diffuse_of_faces = [&](const std::string& binding) {
        const Description d = read_scene(std::string(kSquare) + mat + binding + faces);
        std::string out;
        for (std::uint32_t id : d.meshes[0].triangle_materials) out += rgb(d.materials[id].diffuse);
        return out;
    };
    CHECK(diffuse_of_faces("") == "rrrr");
    CHECK(diffuse_of_faces("MaterialBinding { value OVERALL }") == "rrrr");
    CHECK(diffuse_of_faces("MaterialBinding { value PER_FACE }") == "rrgb");
    CHECK(diffuse_of_faces("MaterialBinding { value PER_PART }") == "rrgb");
    CHECK(diffuse_of_faces("MaterialBinding { value PER_FACE_INDEXED }") == "bbrg");
    // Per vertex: the face's first vertex decides. PER_VERTEX counts vertices: 0, 4, 7.
    CHECK(
        scene_error(std::string(kSquare) + mat + "MaterialBinding { value PER_VERTEX }" + faces) ==
        "t.iv:4:37: material index 4 (face 1, MaterialBinding PER_VERTEX) is out of range: the "
        "Material at 3:1 has 3 values (0..2)");
    // PER_VERTEX_INDEXED with materialIndex parallel to coordIndex: entries 0, 5, 9.
    const Description pvi = read_scene(
        std::string(kSquare) + mat + "MaterialBinding { value PER_VERTEX_INDEXED }" +
        "IndexedFaceSet { coordIndex [ 0, 1, 2, -1, 3, 2, 1 ] materialIndex [ 1, 0, 0, -1, 2, "
        "0, 0 ] }");
    CHECK(rgb(pvi.materials[pvi.meshes[0].triangle_materials[0]].diffuse) == 'g');
    CHECK(rgb(pvi.materials[pvi.meshes[0].triangle_materials[1]].diffuse) == 'b');
    // Shorter fields re-use their last value: every material has ambient 0.1.
    for (const Material& m : pvi.materials) CHECK(m.ambient.x == 0.1f);
    // With materialIndex left out, PER_VERTEX_INDEXED uses coordIndex.
    const Description by_coord =
        read_scene(std::string(kSquare) + mat + "MaterialBinding { value PER_VERTEX_INDEXED }" +
                   "IndexedFaceSet { coordIndex [ 2, 1, 0 ] }");
    CHECK(rgb(by_coord.materials[by_coord.meshes[0].triangle_materials[0]].diffuse) == 'b');
}

TEST_CASE("material index errors: too few values, too short materialIndex", "[iv][mesh]") {
    const std::string two = "Material { diffuseColor [ 1 0 0, 0 1 0 ] }\n";
    CHECK(scene_error(std::string(kSquare) + two + "MaterialBinding { value PER_FACE }\n" +
                      "IndexedFaceSet { coordIndex [ 0, 1, 2, -1, 0, 2, 3, -1, 1, 4, 5 ] }") ==
          "t.iv:5:1: material index 2 (face 2, MaterialBinding PER_FACE) is out of range: the "
          "Material at 3:1 has 2 values (0..1)");
    CHECK(scene_error(std::string(kSquare) + two + "MaterialBinding { value PER_FACE_INDEXED }\n" +
                      "IndexedFaceSet { coordIndex [ 0, 1, 2, -1, 0, 2, 3 ] materialIndex 1 }") ==
          "t.iv:5:68: materialIndex has 1 entries; the binding needs one per face (entry 1 is "
          "missing)");
    CHECK(scene_error(std::string(kSquare) + "MaterialBinding { value PER_FACE }\n" +
                      "IndexedFaceSet { coordIndex [ 0, 1, 2, -1, 0, 2, 3 ] }") ==
          "t.iv:4:1: material index 1 (face 1, MaterialBinding PER_FACE) is out of range: no "
          "Material is in effect, so the only index is 0");
}

TEST_CASE("normals: bindings, world-space transform, errors", "[iv][mesh]") {
    const std::string normals = "Normal { vector [ 0 0 1, 0 0 2, 1 0 0 ] }\n";
    const std::string quad = "IndexedFaceSet { coordIndex [ 0, 1, 2, 3 ] normalIndex [ 0, 1, 1, "
                             "2 ] }";
    // DEFAULT is PER_VERTEX_INDEXED for an IndexedFaceSet.
    const Description d = read_scene(std::string(kSquare) + normals + quad);
    const Mesh& m = d.meshes[0];
    REQUIRE(m.normal_indices.size() == 2);
    REQUIRE(m.normals.size() == 3);
    CHECK(near(m.normals[m.normal_indices[0][0]], {0, 0, 1}));
    CHECK(near(m.normals[m.normal_indices[0][1]], {0, 0, 1})); // normalised
    CHECK(near(m.normals[m.normal_indices[1][2]], {1, 0, 0}));
    // Under a non-uniform scale normals follow the inverse transpose.
    const Description scaled =
        read_scene(std::string(kSquare) + "Normal { vector 1 1 0 }\n" +
                   "NormalBinding { value OVERALL }\nScale { scaleFactor 2 1 1 }\n" + quad);
    const float k = 1 / std::sqrt(1.25f);
    CHECK(near(scaled.meshes[0].normals[0], {0.5f * k, k, 0}));
    // PER_FACE: one per polygon.
    const Description per_face =
        read_scene(std::string(kSquare) + normals + "NormalBinding { value PER_FACE }\n" +
                   "IndexedFaceSet { coordIndex [ 0, 1, 2, -1, 0, 2, 3 "
                   "] }");
    CHECK(per_face.meshes[0].normal_indices[1] == Tri{1, 1, 1});
    CHECK(scene_error(std::string(kSquare) + normals + "NormalBinding { value PER_VERTEX }\n" +
                      "IndexedFaceSet { coordIndex [ 0, 1, 2, 3 ] }") ==
          "t.iv:5:1: normal index 3 (face 0, NormalBinding PER_VERTEX) is out of range: the "
          "Normal at 3:1 has 3 values (0..2)");
    CHECK(scene_error(std::string(kSquare) + "Normal { vector 0 0 0 }\n" +
                      "IndexedFaceSet { coordIndex [ 0, 1, 2 ] normalIndex [ 0, 0, 0 ] }") ==
          "t.iv:3:1: vector 0 of this Normal is zero: a normal needs a direction");
    CHECK(scene_error(std::string(kSquare) + normals +
                      "IndexedFaceSet { coordIndex [ 0, 1, 2, -1, 2, 3, 0 ] normalIndex [ 0, 1 "
                      "] }") ==
          "t.iv:4:66: normalIndex has 2 entries; the binding needs one per coordIndex entry "
          "(entry 2 is missing)");
}

TEST_CASE("creaseAngle generates normals; 0 leaves the geometric normal", "[iv][mesh]") {
    // Two faces folded 90 degrees along the edge 1-2.
    const std::string fold =
        "Coordinate3 { point [ 0 0 0, 1 0 0, 1 1 0, 0 1 0, 1 0 -1, 1 1 -1 ] }\n";
    const std::string faces = "IndexedFaceSet { coordIndex [ 0, 1, 2, 3, -1, 1, 4, 5, 2 ] }";
    CHECK(read_scene(fold + faces).meshes[0].normals.empty());
    const Mesh smooth = read_scene(fold + "ShapeHints { creaseAngle 2 }\n" + faces).meshes[0];
    REQUIRE(smooth.normals.size() == 12);
    // At vertex 1 both faces are within the crease angle. Its triangles are (0 1 2) of the
    // first face, normal (0 0 1), and (1 4 5), (1 5 2) of the second, normal (1 0 0), each of
    // area 1/2: the area-weighted average is (2 0 1) normalised.
    const Vec3 at1 = smooth.normals[smooth.normal_indices[0][1]];
    CHECK(near(at1, normalize(Vec3{2, 0, 1}), 1e-5f));
    // Vertex 0 belongs to the first face only.
    CHECK(near(smooth.normals[smooth.normal_indices[0][0]], {0, 0, 1}));
    const Mesh creased = read_scene(fold + "ShapeHints { creaseAngle 1.0 }\n" + faces).meshes[0];
    CHECK(near(creased.normals[creased.normal_indices[0][1]], {0, 0, 1}));
    CHECK(near(creased.normals[creased.normal_indices[2][0]], {1, 0, 0}));
}

TEST_CASE("ShapeHints: CLOCKWISE reverses triangles, SOLID with an ordering is solid",
          "[iv][mesh]") {
    const Mesh m = read_scene(std::string(kSquare) +
                              "ShapeHints { vertexOrdering CLOCKWISE shapeType SOLID }\n" +
                              "IndexedFaceSet { coordIndex [ 0, 3, 2, 1 ] }")
                       .meshes[0];
    CHECK(m.triangles[0] == Tri{0, 2, 1});
    CHECK(m.triangles[1] == Tri{0, 3, 2});
    CHECK(m.solid);
    const Mesh unordered = read_scene(std::string(kSquare) + "ShapeHints { shapeType SOLID }\n" +
                                      "IndexedFaceSet { coordIndex [ 0, 1, 2 ] }")
                               .meshes[0];
    CHECK_FALSE(unordered.solid);
}

TEST_CASE("texture coordinates: given, indexed, transformed, or Inventor's default", "[iv][mesh]") {
    const std::string tc = "TextureCoordinate2 { point [ 0 0, 1 0, 1 1, 0 1 ] }\n";
    const Mesh given = read_scene(std::string(kSquare) + tc +
                                  "Texture2Transform { translation 0.5 0 scaleFactor 2 2 }\n" +
                                  "IndexedFaceSet { coordIndex [ 0, 1, 2 ] textureCoordIndex [ "
                                  "3, 2, 1 ] }")
                           .meshes[0];
    REQUIRE(given.texcoords.size() == 3);
    // T * S: (0, 1) -> (0.5, 2).
    CHECK(given.texcoords[given.texcoord_indices[0][0]] == Vec2{0.5f, 2});
    CHECK(given.texcoords[given.texcoord_indices[0][1]] == Vec2{2.5f, 2});
    // Without textureCoordIndex the coordinate indices are used.
    const Mesh by_coord =
        read_scene(std::string(kSquare) + tc + "IndexedFaceSet { coordIndex [ 3, 2, 1 ] }")
            .meshes[0];
    CHECK(by_coord.texcoords[by_coord.texcoord_indices[0][0]] == Vec2{0, 1});
    CHECK(scene_error(std::string(kSquare) + tc + "IndexedFaceSet { coordIndex [ 0, 4, 5 ] }") ==
          "t.iv:4:1: texture coordinate index 4 (face 0) is out of range: the TextureCoordinate2 "
          "at 3:1 has 4 values (0..3)");
    // A map flag with no coordinates: s along the longest side of the box (x, 0..2), t along
    // the second (y, 0..1) at the same scale.
    const Description d = read_scene(std::string(kSquare) +
                                     "Texture2 { filename \"a.png\" }\n"
                                     "DEF sheet_difftex IndexedFaceSet { coordIndex [ 0, 4, 5, 3 "
                                     "] }");
    const Mesh& m = d.meshes[0];
    REQUIRE(m.texcoords.size() == 4);
    CHECK(m.texcoord_indices == m.triangles);
    CHECK(m.texcoords[0] == Vec2{0, 0});
    CHECK(m.texcoords[1] == Vec2{1, 0});
    CHECK(m.texcoords[2] == Vec2{1, 0.5f});
    CHECK(m.texcoords[3] == Vec2{0, 0.5f});
}

TEST_CASE("faceType UNKNOWN_FACE_TYPE with polygons warns once", "[iv][mesh]") {
    std::vector<Warning> w;
    read_scene(std::string(kSquare) + "ShapeHints { faceType UNKNOWN_FACE_TYPE }\n" +
                   "DEF q IndexedFaceSet { coordIndex [ 0, 1, 2, 3 ] }\nUSE q",
               &w);
    REQUIRE(w.size() == 1);
    CHECK(w[0].pos.line == 4);
    CHECK(w[0].message.find("fan-triangulated as if convex") != std::string::npos);
}
