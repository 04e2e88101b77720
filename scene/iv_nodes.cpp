#include "scene/iv_nodes.h"

#include <array>
#include <stdexcept>

namespace pips::scene {

namespace {

using F = FieldType;

constexpr EnumValue kCaching[] = {{"OFF", 0}, {"ON", 1}, {"AUTO", 2}};
constexpr EnumValue kBinding[] = {
    {"DEFAULT", 0},  {"OVERALL", 1},          {"PER_PART", 2},   {"PER_PART_INDEXED", 3},
    {"PER_FACE", 4}, {"PER_FACE_INDEXED", 5}, {"PER_VERTEX", 6}, {"PER_VERTEX_INDEXED", 7}};
constexpr EnumValue kWrap[] = {{"REPEAT", 0}, {"CLAMP", 1}};
constexpr EnumValue kTextureModel[] = {{"MODULATE", 0}, {"DECAL", 1}, {"BLEND", 2}};
constexpr EnumValue kVertexOrdering[] = {
    {"UNKNOWN_ORDERING", 0}, {"CLOCKWISE", 1}, {"COUNTERCLOCKWISE", 2}};
constexpr EnumValue kShapeType[] = {{"UNKNOWN_SHAPE_TYPE", 0}, {"SOLID", 1}};
constexpr EnumValue kFaceType[] = {{"UNKNOWN_FACE_TYPE", 0}, {"CONVEX", 1}};
constexpr EnumValue kCylinderParts[] = {{"SIDES", kCylinderSides},
                                        {"TOP", kCylinderTop},
                                        {"BOTTOM", kCylinderBottom},
                                        {"ALL", kCylinderAll}};
constexpr EnumValue kViewportMapping[] = {{"CROP_VIEWPORT_FILL_FRAME", 0},
                                          {"CROP_VIEWPORT_LINE_FRAME", 1},
                                          {"CROP_VIEWPORT_NO_FRAME", 2},
                                          {"ADJUST_CAMERA", 3},
                                          {"LEAVE_ALONE", 4}};

constexpr FieldSpec kSeparator[] = {{"renderCaching", F::sf_enum, "AUTO", kCaching},
                                    {"boundingBoxCaching", F::sf_enum, "AUTO", kCaching},
                                    {"renderCulling", F::sf_enum, "AUTO", kCaching},
                                    {"pickCulling", F::sf_enum, "AUTO", kCaching}};
constexpr FieldSpec kSwitch[] = {{"whichChild", F::sf_int32, "-1"}};
constexpr FieldSpec kInfo[] = {{"string", F::sf_string, "\"<Undefined info>\""}};
constexpr FieldSpec kTransform[] = {{"translation", F::sf_vec3f, "0 0 0"},
                                    {"rotation", F::sf_rotation, "0 0 1 0"},
                                    {"scaleFactor", F::sf_vec3f, "1 1 1"},
                                    {"scaleOrientation", F::sf_rotation, "0 0 1 0"},
                                    {"center", F::sf_vec3f, "0 0 0"}};
constexpr FieldSpec kTranslation[] = {{"translation", F::sf_vec3f, "0 0 0"}};
constexpr FieldSpec kRotation[] = {{"rotation", F::sf_rotation, "0 0 1 0"}};
constexpr FieldSpec kScale[] = {{"scaleFactor", F::sf_vec3f, "1 1 1"}};
constexpr FieldSpec kMatrixTransform[] = {
    {"matrix", F::sf_matrix, "1 0 0 0  0 1 0 0  0 0 1 0  0 0 0 1"}};
constexpr FieldSpec kMaterial[] = {{"ambientColor", F::mf_color, "0.2 0.2 0.2"},
                                   {"diffuseColor", F::mf_color, "0.8 0.8 0.8"},
                                   {"specularColor", F::mf_color, "0 0 0"},
                                   {"emissiveColor", F::mf_color, "0 0 0"},
                                   {"shininess", F::mf_float, "0.2"},
                                   {"transparency", F::mf_float, "0"}};
constexpr FieldSpec kBindingNode[] = {{"value", F::sf_enum, "DEFAULT", kBinding}};
constexpr FieldSpec kTexture2[] = {{"filename", F::sf_string, "\"\""},
                                   {"wrapS", F::sf_enum, "REPEAT", kWrap},
                                   {"wrapT", F::sf_enum, "REPEAT", kWrap},
                                   {"model", F::sf_enum, "MODULATE", kTextureModel},
                                   {"blendColor", F::sf_color, "0 0 0"}};
constexpr FieldSpec kTexture2Transform[] = {{"translation", F::sf_vec2f, "0 0"},
                                            {"rotation", F::sf_float, "0"},
                                            {"scaleFactor", F::sf_vec2f, "1 1"},
                                            {"center", F::sf_vec2f, "0 0"}};
constexpr FieldSpec kTextureCoordinate2[] = {{"point", F::mf_vec2f, "0 0"}};
constexpr FieldSpec kCoordinate3[] = {{"point", F::mf_vec3f, "0 0 0"}};
constexpr FieldSpec kNormal[] = {{"vector", F::mf_vec3f, "[]"}};
constexpr FieldSpec kShapeHints[] = {
    {"vertexOrdering", F::sf_enum, "UNKNOWN_ORDERING", kVertexOrdering},
    {"shapeType", F::sf_enum, "UNKNOWN_SHAPE_TYPE", kShapeType},
    {"faceType", F::sf_enum, "CONVEX", kFaceType},
    {"creaseAngle", F::sf_float, "0"}};
constexpr FieldSpec kIndexedFaceSet[] = {{"coordIndex", F::mf_int32, "0"},
                                         {"materialIndex", F::mf_int32, "-1"},
                                         {"normalIndex", F::mf_int32, "-1"},
                                         {"textureCoordIndex", F::mf_int32, "-1"}};
constexpr FieldSpec kFaceSet[] = {{"startIndex", F::sf_int32, "0"},
                                  {"numVertices", F::mf_int32, "-1"}};
constexpr FieldSpec kSphere[] = {{"radius", F::sf_float, "1"}};
constexpr FieldSpec kCylinder[] = {{"parts", F::sf_bitmask, "ALL", kCylinderParts},
                                   {"radius", F::sf_float, "1"},
                                   {"height", F::sf_float, "2"}};
constexpr FieldSpec kCube[] = {
    {"width", F::sf_float, "2"}, {"height", F::sf_float, "2"}, {"depth", F::sf_float, "2"}};
// SoFile's name defaults to "<Undefined file>"; here to no name, which is an error when read.
constexpr FieldSpec kFile[] = {{"name", F::sf_string, "\"\""}};
constexpr FieldSpec kPointLight[] = {{"on", F::sf_bool, "TRUE"},
                                     {"intensity", F::sf_float, "1"},
                                     {"color", F::sf_color, "1 1 1"},
                                     {"location", F::sf_vec3f, "0 0 1"}};
constexpr FieldSpec kDirectionalLight[] = {{"on", F::sf_bool, "TRUE"},
                                           {"intensity", F::sf_float, "1"},
                                           {"color", F::sf_color, "1 1 1"},
                                           {"direction", F::sf_vec3f, "0 0 -1"}};
constexpr FieldSpec kSpotLight[] = {{"on", F::sf_bool, "TRUE"},
                                    {"intensity", F::sf_float, "1"},
                                    {"color", F::sf_color, "1 1 1"},
                                    {"location", F::sf_vec3f, "0 0 1"},
                                    {"direction", F::sf_vec3f, "0 0 -1"},
                                    {"dropOffRate", F::sf_float, "0"},
                                    {"cutOffAngle", F::sf_float, "0.785398"}};
constexpr FieldSpec kPerspectiveCamera[] = {
    {"viewportMapping", F::sf_enum, "ADJUST_CAMERA", kViewportMapping},
    {"position", F::sf_vec3f, "0 0 1"},
    {"orientation", F::sf_rotation, "0 0 1 0"},
    {"aspectRatio", F::sf_float, "1"},
    {"nearDistance", F::sf_float, "1"},
    {"farDistance", F::sf_float, "10"},
    {"focalDistance", F::sf_float, "5"},
    {"heightAngle", F::sf_float, "0.785398"}};

using R = NodeRole;
using K = NodeKind;

// In NodeKind order: node_spec(kind) indexes it.
constexpr NodeSpec kNodes[] = {
    {"Separator", K::separator, R::group, kSeparator},
    {"Group", K::group, R::group, {}},
    {"Switch", K::switch_node, R::group, kSwitch},
    {"Info", K::info, R::info, kInfo},
    {"Transform", K::transform, R::property, kTransform},
    {"Translation", K::translation, R::property, kTranslation},
    {"Rotation", K::rotation, R::property, kRotation},
    {"Scale", K::scale, R::property, kScale},
    {"MatrixTransform", K::matrix_transform, R::property, kMatrixTransform},
    {"Material", K::material, R::property, kMaterial},
    {"MaterialBinding", K::material_binding, R::property, kBindingNode},
    {"Texture2", K::texture2, R::texture, kTexture2},
    {"Texture2Transform", K::texture2_transform, R::property, kTexture2Transform},
    {"TextureCoordinate2", K::texture_coordinate2, R::property, kTextureCoordinate2},
    {"Coordinate3", K::coordinate3, R::property, kCoordinate3},
    {"Normal", K::normal, R::property, kNormal},
    {"NormalBinding", K::normal_binding, R::property, kBindingNode},
    {"ShapeHints", K::shape_hints, R::property, kShapeHints},
    {"IndexedFaceSet", K::indexed_face_set, R::shape, kIndexedFaceSet},
    {"FaceSet", K::face_set, R::shape, kFaceSet},
    {"Sphere", K::sphere, R::shape, kSphere},
    {"Cylinder", K::cylinder, R::shape, kCylinder},
    {"Cube", K::cube, R::shape, kCube},
    {"File", K::file, R::shape, kFile},
    {"PointLight", K::point_light, R::light, kPointLight},
    {"DirectionalLight", K::directional_light, R::light, kDirectionalLight},
    {"SpotLight", K::spot_light, R::light, kSpotLight},
    {"PerspectiveCamera", K::perspective_camera, R::camera, kPerspectiveCamera},
};
constexpr std::size_t kNodeCount = std::size(kNodes);

constexpr bool kinds_in_order() {
    for (std::size_t i = 0; i < kNodeCount; ++i)
        if (std::size_t(kNodes[i].kind) != i) return false;
    return true;
}
static_assert(kinds_in_order(), "kNodes must be in NodeKind order");

const std::array<std::string_view, kNodeCount>& names_table() {
    static const std::array<std::string_view, kNodeCount> names = [] {
        std::array<std::string_view, kNodeCount> n{};
        for (std::size_t i = 0; i < kNodeCount; ++i) n[i] = kNodes[i].name;
        return n;
    }();
    return names;
}

/// Every node kind's defaults, read once from the table's text by the reader files go through.
const std::array<std::vector<FieldValue>, kNodeCount>& defaults_table() {
    static const std::array<std::vector<FieldValue>, kNodeCount> table = [] {
        std::array<std::vector<FieldValue>, kNodeCount> t;
        for (std::size_t i = 0; i < kNodeCount; ++i) {
            for (const FieldSpec& f : kNodes[i].fields) {
                IvLexer lx = IvLexer::for_fragment(f.default_text, "<default>");
                FieldValue v = read_field_value(lx, f, kNodes[i].name);
                v.given = false;
                v.pos = {};
                t[i].push_back(std::move(v));
            }
        }
        return t;
    }();
    return table;
}

} // namespace

const NodeSpec* find_node_spec(std::string_view type_name) {
    for (const NodeSpec& s : kNodes)
        if (s.name == type_name) return &s;
    return nullptr;
}

const NodeSpec& node_spec(NodeKind kind) {
    return kNodes[std::size_t(kind)];
}

std::span<const std::string_view> node_type_names() {
    return names_table();
}

std::vector<FieldValue> default_fields(const NodeSpec& spec) {
    return defaults_table()[std::size_t(spec.kind)];
}

const FieldValue& IvNode::field(std::string_view name) const {
    for (std::size_t i = 0; i < spec->fields.size(); ++i)
        if (spec->fields[i].name == name) return fields[i];
    throw std::logic_error("node " + std::string(spec->name) + " has no field " +
                           std::string(name));
}

Vec3 IvNode::get_vec3(std::string_view name) const {
    const std::vector<float>& f = field(name).floats;
    return {f.at(0), f.at(1), f.at(2)};
}

} // namespace pips::scene
