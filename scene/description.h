#pragma once
// scene::Description: everything a scene file says, as plain data for the core to compile.
//
// Nothing here traces rays. The .iv reader (scene/iv_convert.h) and the .csg reader
// (scene/csg_file.h) fill it; the compile step flattens it into the core's World. Field defaults
// are Open Inventor's (The Inventor Mentor, appendix "File format"; docs/scene-format.md).
//
// The names Material, Camera and Light also exist in namespace pips (core/world.h): code that
// sees both qualifies them (scene::Material, pips::Material).

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/math/aabb.h"
#include "scene/diagnostics.h"

namespace pips::scene {

struct Vec2 {
    float x = 0, y = 0;
    friend bool operator==(const Vec2&, const Vec2&) = default;
};

/// A 2D affine map of texture coordinates (Texture2Transform):
/// s' = a s + b t + c, t' = d s + e t + f.
struct TexTransform {
    float a = 1, b = 0, c = 0;
    float d = 0, e = 1, f = 0;

    Vec2 apply(const Vec2& st) const { return {a * st.x + b * st.y + c, d * st.x + e * st.y + f}; }
    /// x * y: apply y first, then x.
    friend TexTransform operator*(const TexTransform& x, const TexTransform& y) {
        return {x.a * y.a + x.b * y.d, x.a * y.b + x.b * y.e, x.a * y.c + x.b * y.f + x.c,
                x.d * y.a + x.e * y.d, x.d * y.b + x.e * y.e, x.d * y.c + x.e * y.f + x.f};
    }
    friend bool operator==(const TexTransform&, const TexTransform&) = default;
};

/// The material properties a texture map can drive; the name flag of each is in parentheses.
enum class MapSlot : std::uint8_t {
    diffuse,      ///< difftex: the diffuse colour
    ambient,      ///< ambtex: the ambient colour
    specular,     ///< spectex: the specular colour
    transparency, ///< transmap: transparency, from the red channel
    shininess,    ///< shinymap: shininess, from the red channel, always modulated
    bump,         ///< bumpmap: a height field whose gradient perturbs the normal (red channel)
};
inline constexpr int kMapSlots = 6;

/// Decal: the texel replaces the material value. Modulate: texel times material value. Opacity
/// (transparency maps only, elsewhere read as decal; an OBJ map_d): the texel is an opacity that
/// scales the material's, so transparency becomes 1 - (1 - transparency) * texel.
enum class MapMode : std::uint8_t { decal, modulate, opacity };
/// Texture2 wrapS / wrapT.
enum class Wrap : std::uint8_t { repeat, clamp };

struct TextureMap {
    std::string path; ///< the image file, resolved against the scene's folder; empty: no map
    MapMode mode = MapMode::decal;
    Wrap wrap_s = Wrap::repeat;
    Wrap wrap_t = Wrap::repeat;
    friend bool operator==(const TextureMap&, const TextureMap&) = default;
};

struct Material {
    std::string name; ///< the DEF name of the shape (or group) it was made for
    Vec3 ambient{0.2f, 0.2f, 0.2f};
    Vec3 diffuse{0.8f, 0.8f, 0.8f};
    Vec3 specular{0, 0, 0};
    Vec3 emissive{0, 0, 0};
    float shininess = 0.2f;           ///< Inventor's 0..1
    float transparency = 0.0f;        ///< 0 opaque .. 1 clear
    float index_of_refraction = 1.5f; ///< name flag iorN (Inventor has no field for it)
    /// Weight of the mirror ray: the specular colour, as in the seed tracer, unless the name
    /// flag reflN sets a grey value.
    Vec3 reflectivity{0, 0, 0};
    /// World units of displacement for bump height 1 (name flag bumpscaleN).
    float bump_scale = 0.01f;
    std::array<TextureMap, kMapSlots> maps;

    const TextureMap& map(MapSlot s) const { return maps[std::size_t(s)]; }
};

/// A triangle mesh in world space, from one IndexedFaceSet or FaceSet instance. Polygons are
/// fan-triangulated; triangles are counter-clockwise seen from the front when ShapeHints gave
/// an ordering (CLOCKWISE input is reversed), and as written otherwise.
struct Mesh {
    std::string name; ///< effective DEF name (its own, else the current one)
    SourcePos pos;    ///< the face set node in the .iv file
    std::vector<Vec3> positions;
    std::vector<std::array<std::uint32_t, 3>> triangles; ///< into positions
    /// Unit world-space normals, and per triangle the normal of each corner; both empty when the
    /// file gave none and creaseAngle is 0 (use the geometric normal).
    std::vector<Vec3> normals;
    std::vector<std::array<std::uint32_t, 3>> normal_indices;
    /// Texture coordinates after Texture2Transform, and per triangle those of each corner; both
    /// empty when the file gave none and no map asks for Inventor's default mapping.
    std::vector<Vec2> texcoords;
    std::vector<std::array<std::uint32_t, 3>> texcoord_indices;
    std::vector<std::uint32_t> triangle_materials; ///< per triangle, into Description::materials
    bool solid = false;       ///< ShapeHints SOLID with a known vertex ordering: a closed surface
    bool csg_operand = false; ///< rendered only as part of its CSG tree
};

enum class ShapeKind : std::uint8_t { sphere, cylinder, cube };

/// Cylinder parts (SoCylinder::Part).
inline constexpr std::uint8_t kCylinderSides = 1, kCylinderTop = 2, kCylinderBottom = 4,
                              kCylinderAll = 7;

/// An analytic shape in its object space, placed by object_to_world (non-singular, finite).
/// Sphere: radius about the origin. Cylinder: radius, height along y, centred. Cube: size
/// (width x, height y, depth z), centred.
struct Shape {
    ShapeKind kind = ShapeKind::sphere;
    std::string name;
    SourcePos pos;
    Affine object_to_world;
    float radius = 1.0f;
    float height = 2.0f;
    Vec3 size{2, 2, 2};
    std::uint8_t cylinder_parts = kCylinderAll;
    /// Material of each part, into Description::materials. Cube: front (+z), back, left (-x),
    /// right, top (+y), bottom. Cylinder: sides, top, bottom (the rest repeat sides). Sphere: [0].
    /// All equal unless MaterialBinding was PER_PART or PER_FACE (indexed or not).
    std::array<std::uint32_t, 6> part_materials{};
    TexTransform uv; ///< applied to Inventor's default texture coordinates of the shape
    bool csg_operand = false;
};

/// A shape a CSG leaf stands for.
struct ShapeRef {
    enum class Kind : std::uint8_t { mesh, shape };
    Kind kind = Kind::shape;
    std::uint32_t index = 0; ///< into Description::meshes or Description::shapes
    friend bool operator==(const ShapeRef&, const ShapeRef&) = default;
};

enum class CsgOp : std::uint8_t { leaf, unite, subtract, intersect };

struct CsgNode {
    CsgOp op = CsgOp::leaf;
    int left = -1, right = -1; ///< operator: nodes of the same tree; subtract is left - right
    ShapeRef operand;          ///< leaf
};

/// One tree of the .csg file, with the trees it names inlined: one primitive of the scene.
struct CsgTree {
    std::string name;
    SourcePos pos;              ///< in the .csg file
    std::vector<CsgNode> nodes; ///< nodes[0] is the root; operands follow their operator
};

enum class LightKind : std::uint8_t { point, directional, spot, area };

/// A light in world space. Emitted colour is colour * intensity for every kind.
struct Light {
    LightKind kind = LightKind::point;
    std::string name;
    SourcePos pos;
    Vec3 colour{1, 1, 1};
    float intensity = 1.0f;
    Vec3 position{0, 0, 1};   ///< point, spot
    Vec3 direction{0, 0, -1}; ///< unit; directional (the way the light travels), spot
    float drop_off_rate = 0;  ///< spot, 0..1
    float cut_off_angle = 0;  ///< spot, radians from the axis
    /// Area: the parallelogram corner + s edge_u + t edge_v, s and t in [0, 1]; its front (the
    /// counter-clockwise side of the face) is along edge_u x edge_v. colour is the face's
    /// emissiveColor, intensity 1.
    Vec3 corner{0, 0, 0}, edge_u{0, 0, 0}, edge_v{0, 0, 0};
};

/// PerspectiveCamera in world space.
struct Camera {
    SourcePos pos;
    Vec3 position{0, 0, 1};
    Vec3 forward{0, 0, -1}; ///< unit
    Vec3 up{0, 1, 0};       ///< unit, perpendicular to forward
    float height_angle = 0.785398f;
    float aspect_ratio = 1.0f;
    float near_distance = 1.0f, far_distance = 10.0f, focal_distance = 5.0f;
};

/// What was read, for `pips info` and tests.
struct ReadStats {
    std::map<std::string, int> nodes; ///< nodes written in the file, by type (a USE is not one)
    std::map<std::string, int> flags; ///< DEF names carrying each flag
    int uses = 0;                     ///< USE references
    int degenerate_faces = 0;         ///< polygons of fewer than 3 vertices, left out
    int lights_off = 0;               ///< lights with `on FALSE`, left out
    int warnings = 0;
};

struct Description {
    std::string source;     ///< the .iv file as named to the reader
    std::string csg_source; ///< the .csg file, or empty when there was none
    std::vector<Material> materials;
    std::vector<Mesh> meshes;
    std::vector<Shape> shapes;
    std::vector<CsgTree> csg_trees;
    std::vector<Light> lights;
    std::optional<Camera> camera; ///< the first PerspectiveCamera; none: the renderer picks one
    ReadStats stats;

    std::size_t triangle_count() const;
};

/// World-space bounds of all meshes and shapes (CSG operands included: a tree lies within its
/// operands' union). Lights are left out.
AABB bounds(const Description& d);

/// Object-space bounds of an analytic shape.
AABB object_bounds(const Shape& s);

const char* to_string(ShapeKind k);
const char* to_string(LightKind k);
const char* to_string(MapSlot s);

} // namespace pips::scene
