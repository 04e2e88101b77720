#pragma once
// The node types of the Inventor subset with their fields and defaults, and the parsed node
// graph. Each table row is the "FILE FORMAT/DEFAULTS" section of the node's page in the Open
// Inventor 2.1 reference manual (also The Inventor Mentor, ch. 11).

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/math/vec3.h"
#include "scene/description.h"
#include "scene/iv_fields.h"
#include "scene/name_flags.h"

namespace pips::scene {

enum class NodeKind : std::uint8_t {
    separator,
    group,
    switch_node,
    info,
    transform,
    translation,
    rotation,
    scale,
    matrix_transform,
    material,
    material_binding,
    texture2,
    texture2_transform,
    texture_coordinate2,
    coordinate3,
    normal,
    normal_binding,
    shape_hints,
    indexed_face_set,
    face_set,
    sphere,
    cylinder,
    cube,
    file,
    point_light,
    directional_light,
    spot_light,
    perspective_camera,
};

/// What a node does during traversal; decides which name flags mean something on it.
enum class NodeRole : std::uint8_t { group, property, texture, shape, light, camera, info };

struct NodeSpec {
    std::string_view name;
    NodeKind kind;
    NodeRole role;
    std::span<const FieldSpec> fields;
};

/// MaterialBinding and NormalBinding values (SoMaterialBinding::Binding).
enum class Binding : std::int32_t {
    default_binding,
    overall,
    per_part,
    per_part_indexed,
    per_face,
    per_face_indexed,
    per_vertex,
    per_vertex_indexed,
};
/// ShapeHints values (SoShapeHints).
enum class VertexOrdering : std::int32_t { unknown, clockwise, counterclockwise };
enum class ShapeType : std::int32_t { unknown, solid };
enum class FaceType : std::int32_t { unknown, convex };

const NodeSpec* find_node_spec(std::string_view type_name);
const NodeSpec& node_spec(NodeKind kind);
/// All node type names, for "did you mean" hints.
std::span<const std::string_view> node_type_names();

struct IvNode {
    const NodeSpec* spec = nullptr;
    std::string def_name;                ///< empty without DEF
    NameFlags flags;                     ///< read from def_name when the node was parsed
    SourcePos pos;                       ///< where the node starts: its DEF, else its type name
    std::vector<FieldValue> fields;      ///< one per spec field; the default where not written
    std::vector<const IvNode*> children; ///< group nodes only; a USE repeats a node

    NodeKind kind() const { return spec->kind; }
    std::string_view type_name() const { return spec->name; }

    /// The field of that name; a name the spec does not have is a programming error
    /// (std::logic_error), never an input error.
    const FieldValue& field(std::string_view name) const;
    float get_float(std::string_view name) const { return field(name).floats.at(0); }
    std::int32_t get_int(std::string_view name) const { return field(name).ints.at(0); }
    Vec3 get_vec3(std::string_view name) const;
};

/// Fields of a new node of that kind, each holding its default.
std::vector<FieldValue> default_fields(const NodeSpec& spec);

/// A parsed .iv file: every node (DEF'd or not) owned here, the top-level nodes in order.
struct IvFile {
    std::string file;
    std::string version;
    std::vector<std::unique_ptr<IvNode>> nodes;
    std::vector<const IvNode*> roots;
    ReadStats stats; ///< nodes, uses, flags and warnings so far
};

} // namespace pips::scene
