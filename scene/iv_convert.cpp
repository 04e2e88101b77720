#include "scene/iv_convert.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <set>

#include "core/error.h"
#include "scene/face_set.h"
#include "scene/iv_parser.h"
#include "scene/load.h"
#include "scene/obj_file.h"
#include "scene/obj_instance.h"

namespace pips::scene {

namespace {

constexpr float kPi = 3.14159265358979f;
constexpr std::uint32_t kNoMaterial = std::numeric_limits<std::uint32_t>::max();

std::string at(SourcePos p) {
    return std::to_string(p.line) + ":" + std::to_string(p.column);
}

std::string num(float v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", double(v));
    return buf;
}

bool finite(const Vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

bool finite(const Affine& m) {
    return finite(m.cx) && finite(m.cy) && finite(m.cz) && finite(m.p);
}

/// The traversal state a Separator saves and restores (SoSeparator: "all state elements").
struct State {
    Affine matrix;
    const IvNode* material = nullptr; ///< none: Inventor's default material
    Binding material_binding = Binding::default_binding;
    Binding normal_binding = Binding::default_binding;
    const IvNode* coordinates = nullptr;
    const IvNode* normals = nullptr;
    const IvNode* texcoords = nullptr;
    std::array<const IvNode*, kMapSlots> textures{}; ///< the Texture2 filling each map slot
    TexTransform texture_matrix;
    VertexOrdering ordering = VertexOrdering::unknown;
    ShapeType shape_type = ShapeType::unknown;
    FaceType face_type = FaceType::convex;
    float crease_angle = 0;
    const IvNode* named = nullptr; ///< the group node whose DEF name is current
    int inherited_which = -1;      ///< whichChild for a Switch set to SO_SWITCH_INHERIT (-2)
};

/// Materials are made per (Material node, value index, name with its flags, textures of the
/// slots asked for): shapes that share all four share the Description material.
struct MaterialKey {
    const IvNode* material;
    std::int32_t index;
    const IvNode* named;
    std::array<const IvNode*, kMapSlots> textures;
    auto operator<=>(const MaterialKey&) const = default;
};

class Converter {
public:
    Converter(const IvFile& file, const std::filesystem::path& scene_dir, const ReadLimits& limits,
              const WarningSink& warn)
        : file_(file), scene_dir_(scene_dir), limits_(limits), warn_(warn) {}

    Description run() {
        out_.source = file_.file;
        out_.stats = file_.stats;
        State state;
        for (const IvNode* root : file_.roots) traverse(*root, state, 1);
        return std::move(out_);
    }

private:
    [[noreturn]] void fail(SourcePos pos, const std::string& what) const {
        fail_at(file_.file, pos, what);
    }
    void warn(SourcePos pos, const std::string& message) {
        ++out_.stats.warnings;
        if (warn_) warn_({file_.file, pos, message});
    }
    static SourcePos pos_of(const IvNode& n, std::string_view field) {
        const FieldValue& f = n.field(field);
        return f.given ? f.pos : n.pos;
    }
    std::string label(const IvNode& n) const {
        return std::string(n.type_name()) + (n.def_name.empty() ? "" : " " + n.def_name);
    }

    // The recursion runs through traverse() alone, once per nesting level (up to max_depth,
    // USE included), so its frame is kept small: grouping is handled here, every other node in
    // apply(), and messages are built in out-of-line functions. Under AddressSanitizer a frame
    // with the other handlers inlined overflowed an 8 MiB stack at 1000 levels.
    void traverse(const IvNode& n, State& s, int depth) {
        if (depth > limits_.max_depth) fail_depth(n);
        if (++visits_ > limits_.max_node_visits) fail_visits(n);
        switch (n.kind()) {
        case NodeKind::separator: {
            const State saved = s;
            if (!n.def_name.empty()) s.named = &n;
            for (const IvNode* c : n.children) traverse(*c, s, depth + 1);
            s = saved;
            break;
        }
        case NodeKind::group:
            // SoGroup does not save state: what its children set stays set after it.
            if (!n.def_name.empty()) s.named = &n;
            for (const IvNode* c : n.children) traverse(*c, s, depth + 1);
            break;
        case NodeKind::switch_node: {
            // SoSwitch: -1 none, -2 inherit, -3 all; the chosen child is traversed as in a Group.
            const int which = switch_choice(n, s);
            if (!n.def_name.empty()) s.named = &n;
            s.inherited_which = which;
            if (which == -3)
                for (const IvNode* c : n.children) traverse(*c, s, depth + 1);
            else if (which >= 0)
                traverse(*n.children[std::size_t(which)], s, depth + 1);
            break;
        }
        default:
            apply(n, s);
            break;
        }
    }

    [[noreturn, gnu::noinline]] void fail_depth(const IvNode& n) const {
        fail(n.pos, "nodes are nested deeper than " + std::to_string(limits_.max_depth) +
                        " levels (counting the nodes that USE brings in)");
    }
    [[noreturn, gnu::noinline]] void fail_visits(const IvNode& n) const {
        fail(n.pos, "the scene expands to more than " + std::to_string(limits_.max_node_visits) +
                        " node instances through USE");
    }

    [[gnu::noinline]] int switch_choice(const IvNode& n, const State& s) const {
        int which = n.get_int("whichChild");
        if (which == -2) which = s.inherited_which;
        if (which < -3 || which >= int(n.children.size()))
            fail(pos_of(n, "whichChild"),
                 "Switch whichChild " + std::to_string(which) + " is out of range: it has " +
                     std::to_string(n.children.size()) + " children" +
                     (n.children.empty() ? ""
                                         : " (0.." + std::to_string(n.children.size() - 1) + ")") +
                     "; -1 is none, -2 inherit, -3 all");
        return which;
    }

    /// Every node that is not a group: state changes, shapes, lights, the camera.
    [[gnu::noinline]] void apply(const IvNode& n, State& s) {
        switch (n.kind()) {
        case NodeKind::separator:
        case NodeKind::group:
        case NodeKind::switch_node:
        case NodeKind::info:
            break;
        case NodeKind::transform:
        case NodeKind::translation:
        case NodeKind::rotation:
        case NodeKind::scale:
        case NodeKind::matrix_transform:
            s.matrix = s.matrix * local_matrix(n);
            break;
        case NodeKind::material:
            check_material(n);
            s.material = &n;
            break;
        case NodeKind::material_binding:
            s.material_binding = Binding(n.get_int("value"));
            break;
        case NodeKind::normal_binding:
            s.normal_binding = Binding(n.get_int("value"));
            break;
        case NodeKind::texture2:
            // A Texture2 without map words in its DEF name is the current texture of every slot;
            // with them (DEF marks_bumpmap Texture2) it fills only those slots.
            for (int slot = 0; slot < kMapSlots; ++slot)
                if (n.flags.maps == 0 || n.flags.has_map(MapSlot(slot))) s.textures[slot] = &n;
            break;
        case NodeKind::texture2_transform:
            s.texture_matrix = s.texture_matrix * texture_local(n);
            break;
        case NodeKind::texture_coordinate2:
            s.texcoords = &n;
            break;
        case NodeKind::coordinate3:
            s.coordinates = &n;
            break;
        case NodeKind::normal:
            s.normals = &n;
            break;
        case NodeKind::shape_hints: {
            s.ordering = VertexOrdering(n.get_int("vertexOrdering"));
            s.shape_type = ShapeType(n.get_int("shapeType"));
            s.face_type = FaceType(n.get_int("faceType"));
            const float crease = n.get_float("creaseAngle");
            if (!(crease >= 0))
                fail(pos_of(n, "creaseAngle"),
                     "ShapeHints creaseAngle must be 0 or more (radians), found " + num(crease));
            s.crease_angle = crease;
            break;
        }
        case NodeKind::indexed_face_set:
        case NodeKind::face_set:
            add_face_set(n, s);
            break;
        case NodeKind::sphere:
        case NodeKind::cylinder:
        case NodeKind::cube:
            add_shape(n, s);
            break;
        case NodeKind::file:
            add_file(n, s);
            break;
        case NodeKind::point_light:
        case NodeKind::directional_light:
        case NodeKind::spot_light:
            add_light(n, s);
            break;
        case NodeKind::perspective_camera:
            set_camera(n, s);
            break;
        }
    }

    /// An SFRotation field as a transform; a zero axis is an error unless the angle is 0.
    Affine rotation_of(const IvNode& n, std::string_view field) const {
        const std::vector<float>& r = n.field(field).floats;
        const Vec3 axis{r[0], r[1], r[2]};
        if (r[3] == 0) return Affine::identity();
        const float len = length(axis);
        if (!(len > 0) || !std::isfinite(len))
            fail(pos_of(n, field), std::string(n.type_name()) + " " + std::string(field) +
                                       " has a zero (or overflowing) axis with angle " + num(r[3]) +
                                       ": expected 'x y z angle' with a direction");
        return Affine::rotate(axis, r[3]);
    }

    Affine local_matrix(const IvNode& n) const {
        switch (n.kind()) {
        case NodeKind::translation:
            return Affine::translate(n.get_vec3("translation"));
        case NodeKind::rotation:
            return rotation_of(n, "rotation");
        case NodeKind::scale:
            return Affine::scale(n.get_vec3("scaleFactor"));
        case NodeKind::matrix_transform: {
            Affine m;
            if (!affine_from_inventor_matrix(n.field("matrix").floats.data(), m))
                fail(pos_of(n, "matrix"),
                     "MatrixTransform is projective: its last column must be 0 0 0 w with w != 0 "
                     "(Inventor matrices are written row by row for row vectors, translation in "
                     "the last row)");
            return m;
        }
        default: {
            rotation_of(n, "rotation"); // report a bad axis where it is written
            rotation_of(n, "scaleOrientation");
            const std::vector<float>& r = n.field("rotation").floats;
            const std::vector<float>& so = n.field("scaleOrientation").floats;
            return transform_matrix(n.get_vec3("translation"), {r[0], r[1], r[2]}, r[3],
                                    n.get_vec3("scaleFactor"), {so[0], so[1], so[2]}, so[3],
                                    n.get_vec3("center"));
        }
        }
    }

    /// SoTexture2Transform: T * C * R * S * C^-1 on texture coordinates.
    static TexTransform texture_local(const IvNode& n) {
        const std::vector<float>& t = n.field("translation").floats;
        const std::vector<float>& sc = n.field("scaleFactor").floats;
        const std::vector<float>& c = n.field("center").floats;
        const float a = n.get_float("rotation");
        const float cs = std::cos(a), sn = std::sin(a);
        const TexTransform translate{1, 0, t[0], 0, 1, t[1]};
        const TexTransform to_center{1, 0, c[0], 0, 1, c[1]};
        const TexTransform rotate{cs, -sn, 0, sn, cs, 0};
        const TexTransform scale{sc[0], 0, 0, 0, sc[1], 0};
        const TexTransform from_center{1, 0, -c[0], 0, 1, -c[1]};
        return translate * to_center * rotate * scale * from_center;
    }

    void check_material(const IvNode& n) const {
        for (const char* f : {"ambientColor", "diffuseColor", "specularColor", "emissiveColor"}) {
            const std::vector<float>& v = n.field(f).floats;
            for (std::size_t i = 0; i < v.size(); ++i)
                if (v[i] < 0)
                    fail(pos_of(n, f), std::string("Material ") + f + " value " +
                                           std::to_string(i / 3) + " has a negative component (" +
                                           num(v[i]) + "): colours are 0 or more");
        }
        for (const char* f : {"shininess", "transparency"}) {
            const std::vector<float>& v = n.field(f).floats;
            for (std::size_t i = 0; i < v.size(); ++i)
                if (!(v[i] >= 0 && v[i] <= 1))
                    fail(pos_of(n, f), std::string("Material ") + f + " value " +
                                           std::to_string(i) + " is " + num(v[i]) +
                                           ": expected 0 to 1");
        }
    }

    /// Number of values of a Material: its longest field (Inventor 2.1 indexes every field with
    /// the same index and re-uses the last value of shorter ones; VRML 1.0 spec, Material).
    static int material_period(const IvNode* material) {
        if (!material) return 1;
        std::size_t period = 1;
        for (const char* f : {"ambientColor", "diffuseColor", "specularColor", "emissiveColor"})
            period = std::max(period, material->field(f).floats.size() / 3);
        for (const char* f : {"shininess", "transparency"})
            period = std::max(period, material->field(f).floats.size());
        return int(std::min<std::size_t>(period, std::numeric_limits<int>::max()));
    }

    /// Value `index` of a material field (width 1 or 3); an empty field gives `fallback`.
    static const float* material_value(const IvNode* material, const char* field, int width,
                                       std::int32_t index, const float* fallback) {
        if (!material) return fallback;
        const std::vector<float>& v = material->field(field).floats;
        const std::size_t count = v.size() / std::size_t(width);
        if (count == 0) return fallback;
        const std::size_t i = std::min(std::size_t(index), count - 1);
        return &v[i * std::size_t(width)];
    }

    /// A file name of the scene (a texture, an OBJ mesh) as a path: relative to the scene's folder.
    std::string resolve_path(const std::string& filename) const {
        const std::filesystem::path p(filename);
        if (p.is_absolute() || scene_dir_.empty()) return p.lexically_normal().string();
        return (scene_dir_ / p).lexically_normal().string();
    }

    std::uint32_t material_for(const State& s, const IvNode* named, std::int32_t index) {
        MaterialKey key{s.material, index, named, {}};
        const NameFlags* flags = named ? &named->flags : nullptr;
        if (flags)
            for (int slot = 0; slot < kMapSlots; ++slot)
                if (flags->has_map(MapSlot(slot))) key.textures[slot] = s.textures[slot];
        if (const auto it = materials_.find(key); it != materials_.end()) return it->second;

        Material m;
        if (named) m.name = named->def_name;
        static const float kAmbient[3] = {0.2f, 0.2f, 0.2f}, kDiffuse[3] = {0.8f, 0.8f, 0.8f},
                           kZero[3] = {0, 0, 0}, kShininess = 0.2f, kTransparency = 0.0f;
        auto colour = [&](const char* f, const float* fallback) {
            const float* v = material_value(s.material, f, 3, index, fallback);
            return Vec3{v[0], v[1], v[2]};
        };
        m.ambient = colour("ambientColor", kAmbient);
        m.diffuse = colour("diffuseColor", kDiffuse);
        m.specular = colour("specularColor", kZero);
        m.emissive = colour("emissiveColor", kZero);
        m.shininess = *material_value(s.material, "shininess", 1, index, &kShininess);
        m.transparency = *material_value(s.material, "transparency", 1, index, &kTransparency);
        m.reflectivity = m.specular;
        if (flags) {
            if (flags->ior) m.index_of_refraction = *flags->ior;
            if (flags->bump_scale) m.bump_scale = *flags->bump_scale;
            if (flags->reflectivity)
                m.reflectivity = {*flags->reflectivity, *flags->reflectivity, *flags->reflectivity};
            for (int slot = 0; slot < kMapSlots; ++slot) {
                const MapSlot ms = MapSlot(slot);
                if (!flags->has_map(ms)) continue;
                const IvNode* tex = s.textures[slot];
                if (!tex || tex->field("filename").text.empty()) {
                    if (missing_texture_warned_.insert({named, slot}).second)
                        warn(named->pos, "flag '" + std::string(map_flag(ms)) + "' of " +
                                             in_quotes(named->def_name) + " asks for a " +
                                             to_string(ms) +
                                             " map but no Texture2 with a filename is in effect; "
                                             "the map is left out");
                    continue;
                }
                TextureMap& map = m.maps[std::size_t(slot)];
                map.path = resolve_path(tex->field("filename").text);
                map.wrap_s = Wrap(tex->get_int("wrapS"));
                map.wrap_t = Wrap(tex->get_int("wrapT"));
                // The seed's rule: decal unless the ...mode flag asks to modulate; shininess
                // always modulates; a bump map has no mode (it is a height field).
                map.mode = ms == MapSlot::shininess || (ms != MapSlot::bump && flags->modulates(ms))
                               ? MapMode::modulate
                               : MapMode::decal;
            }
        }
        const auto id = std::uint32_t(out_.materials.size());
        out_.materials.push_back(std::move(m));
        materials_.emplace(key, id);
        return id;
    }

    /// Shapes need an invertible, finite object-to-world transform.
    void check_matrix(const IvNode& n, const Affine& m) const {
        const float det = m.determinant();
        if (!finite(m) || !std::isfinite(det))
            fail(n.pos, label(n) + " is under a transform that overflows the float range");
        if (det == 0)
            fail(n.pos, label(n) + " is under a singular transform (determinant 0: a Scale "
                                   "with a zero factor?)");
    }

    void check_positive(const IvNode& n, const char* field) const {
        const float v = n.get_float(field);
        if (!(v > 0))
            fail(pos_of(n, field), std::string(n.type_name()) + " " + field +
                                       " must be greater than 0, found " + num(v));
    }

    /// The node whose DEF name gives a shape its flags: its own, else the current one. A shape's
    /// own name hides the current name's flags; that is reported once per shape node.
    const IvNode* named_for(const IvNode& n, const State& s) {
        if (n.def_name.empty()) return s.named;
        if (s.named && !s.named->flags.empty()) {
            std::string hidden;
            for (const std::string& f : s.named->flags.found)
                if (std::find(n.flags.found.begin(), n.flags.found.end(), f) == n.flags.found.end())
                    hidden += (hidden.empty() ? "'" : ", '") + f + "'";
            if (!hidden.empty() && hidden_flags_warned_.insert(&n).second)
                warn(n.pos, "the DEF name " + in_quotes(n.def_name) + " of this " +
                                std::string(n.type_name()) + " hides " + hidden + " of " +
                                in_quotes(s.named->def_name) +
                                ": a shape takes its flags from one name, its own (repeat them "
                                "there)");
        }
        return &n;
    }

    /// An area light is a face set: the flag on any other shape is an error.
    void check_no_area_light(const IvNode& n, const IvNode* named) const {
        if (named && named->flags.area_light)
            fail(n.pos, "flag 'arealight' of " + in_quotes(named->def_name) + " on a " +
                            std::string(n.type_name()) +
                            ": an area light is a FaceSet or IndexedFaceSet of one 4-vertex face");
    }

    void add_shape(const IvNode& n, const State& s) {
        const IvNode* named = named_for(n, s);
        check_no_area_light(n, named);
        check_matrix(n, s.matrix);
        Shape sh;
        sh.pos = n.pos;
        sh.name = named ? named->def_name : "";
        sh.object_to_world = s.matrix;
        sh.uv = s.texture_matrix;
        sh.csg_operand = named && named->flags.use_csg;
        int parts = 1;
        switch (n.kind()) {
        case NodeKind::sphere:
            sh.kind = ShapeKind::sphere;
            check_positive(n, "radius");
            sh.radius = n.get_float("radius");
            break;
        case NodeKind::cylinder:
            sh.kind = ShapeKind::cylinder;
            check_positive(n, "radius");
            check_positive(n, "height");
            sh.radius = n.get_float("radius");
            sh.height = n.get_float("height");
            sh.cylinder_parts = std::uint8_t(n.get_int("parts") & kCylinderAll);
            parts = 3;
            break;
        default:
            sh.kind = ShapeKind::cube;
            for (const char* f : {"width", "height", "depth"}) check_positive(n, f);
            sh.size = {n.get_float("width"), n.get_float("height"), n.get_float("depth")};
            parts = 6;
            break;
        }
        const Binding b = s.material_binding;
        const bool per_part =
            parts > 1 && (b == Binding::per_part || b == Binding::per_face ||
                          b == Binding::per_part_indexed || b == Binding::per_face_indexed);
        const int period = material_period(s.material);
        if (per_part && period < parts)
            fail(n.pos, label(n) + " has " + std::to_string(parts) +
                            " parts bound PER_PART, but the Material " +
                            (s.material ? "at " + at(s.material->pos) + " " : "in effect ") +
                            "has " + std::to_string(period) + " values (0.." +
                            std::to_string(period - 1) + ")");
        for (int i = 0; i < 6; ++i)
            sh.part_materials[std::size_t(i)] =
                material_for(s, named, per_part ? std::int32_t(i < parts ? i : 0) : 0);
        out_.shapes.push_back(std::move(sh));
    }

    FaceSetContext face_set_context(const IvNode& n, const State& s) const {
        FaceSetContext ctx;
        ctx.file = file_.file;
        ctx.node = &n;
        ctx.coordinates = s.coordinates;
        ctx.normals = s.normals;
        ctx.texcoords = s.texcoords;
        ctx.material_binding = s.material_binding;
        ctx.normal_binding = s.normal_binding;
        ctx.object_to_world = s.matrix;
        ctx.texture_matrix = s.texture_matrix;
        ctx.ordering = s.ordering;
        ctx.shape_type = s.shape_type;
        ctx.face_type = s.face_type;
        ctx.crease_angle = s.crease_angle;
        ctx.material_period = material_period(s.material);
        ctx.material_pos = s.material ? s.material->pos : SourcePos{};
        return ctx;
    }

    void add_face_set(const IvNode& n, const State& s) {
        const IvNode* named = named_for(n, s);
        check_matrix(n, s.matrix);
        if (named && named->flags.area_light) {
            if (named->flags.use_csg)
                fail(n.pos, in_quotes(named->def_name) +
                                " has both 'arealight' and 'useCSG': a light is not a CSG operand");
            add_area_light(n, s, named);
            return;
        }
        FaceSetContext ctx = face_set_context(n, s);
        ctx.default_texcoords = named && named->flags.maps != 0;
        ctx.triangle_budget = limits_.max_triangles - triangles_;
        ctx.triangle_limit = limits_.max_triangles;
        // Description material per Inventor index, looked up once per face: a table for the
        // usual Material sizes, a map for a huge one, so that each instance stays cheap.
        constexpr int kTableLimit = 1 << 16;
        std::vector<std::uint32_t> table(std::size_t(std::min(ctx.material_period, kTableLimit)),
                                         kNoMaterial);
        std::map<std::int32_t, std::uint32_t> map;
        ctx.material = [&](std::int32_t i) {
            std::uint32_t& id = i < kTableLimit ? table[std::size_t(i)]
                                                : map.try_emplace(i, kNoMaterial).first->second;
            if (id == kNoMaterial) id = material_for(s, named, i);
            return id;
        };
        FaceSetStats fs;
        Mesh mesh = build_face_set(ctx, fs);
        out_.stats.degenerate_faces += fs.degenerate_faces;
        if (fs.non_convex_risk && non_convex_warned_.insert(&n).second)
            warn(n.pos, "ShapeHints faceType is UNKNOWN_FACE_TYPE and this " +
                            std::string(n.type_name()) +
                            " has faces of more than 3 vertices: they are fan-triangulated as if "
                            "convex");
        mesh.name = named ? named->def_name : "";
        mesh.csg_operand = named && named->flags.use_csg;
        triangles_ += mesh.triangles.size();
        out_.meshes.push_back(std::move(mesh));
    }

    /// An OBJ file read for File nodes, once per path: its contents, and the scene material of
    /// each of its materials (kNoMaterial for the default one, which each File replaces with the
    /// Material in effect).
    struct ObjFile {
        ObjContents contents;
        std::vector<std::uint32_t> materials;
    };

    /// The OBJ file a File node names, read on first use. Errors about the name are the .iv
    /// file's, at the name; errors inside the OBJ file are its own, and say which File read it.
    const ObjFile& obj_file(const IvNode& n) {
        const std::string& name = n.field("name").text;
        const SourcePos at_name = pos_of(n, "name");
        if (name.empty())
            fail(n.pos, "File needs a name: the Wavefront OBJ file to read, as in File { name "
                        "\"mesh.obj\" } (relative to the scene's folder)");
        if (!is_obj_path(name))
            fail(at_name, "File name " + in_quotes(name) +
                              " is not a Wavefront OBJ file: File reads .obj meshes only");
        const std::string path = resolve_path(name);
        if (const auto it = obj_files_.find(path); it != obj_files_.end()) return it->second;
        std::string text;
        try {
            // Regular files only: a FIFO would never end.
            std::error_code ec;
            const auto status = std::filesystem::status(path, ec);
            if (std::filesystem::exists(status) && !std::filesystem::is_regular_file(status) &&
                !std::filesystem::is_directory(status))
                throw Error("cannot read '" + path + "': not a regular file");
            text = read_file_bytes(path);
        } catch (const Error& e) {
            fail(at_name, "File name " + in_quotes(name) + ": " + e.what());
        }
        ObjFile obj;
        try {
            obj.contents = read_obj_contents(
                text, path, std::filesystem::path(path).parent_path(),
                [&](const Warning& w) {
                    ++out_.stats.warnings;
                    if (warn_) warn_(w);
                },
                limits_);
        } catch (const Error& e) {
            throw Error(std::string(e.what()) + " (in the OBJ file the File at " + file_.file +
                        ":" + at(n.pos) + " reads)");
        }
        const std::vector<Material>& materials = obj.contents.scene.materials;
        for (std::size_t i = 0; i < materials.size(); ++i) {
            if (obj.contents.default_material == i) {
                obj.materials.push_back(kNoMaterial);
                continue;
            }
            obj.materials.push_back(std::uint32_t(out_.materials.size()));
            out_.materials.push_back(materials[i]);
        }
        return obj_files_.emplace(path, std::move(obj)).first->second;
    }

    /// File { name "mesh.obj" }: the OBJ's meshes under the transform and texture transform in
    /// effect, with the .mtl materials of its faces, and the Material in effect (with the name
    /// flags of the shape's name) for faces without one.
    void add_file(const IvNode& n, const State& s) {
        const IvNode* named = named_for(n, s);
        check_no_area_light(n, named);
        check_matrix(n, s.matrix);
        const ObjFile& obj = obj_file(n);
        const Description& mesh = obj.contents.scene;
        const std::size_t count = mesh.triangle_count();
        if (count > limits_.max_triangles - triangles_)
            fail(n.pos, "with the " + std::to_string(count) + " triangles of " + mesh.source +
                            " the scene passes its limit of " +
                            std::to_string(limits_.max_triangles) +
                            " triangles (is a big mesh USEd many times?)");
        std::vector<std::uint32_t> materials = obj.materials;
        const std::optional<std::uint32_t> fallback = obj.contents.default_material;
        if (fallback) materials[*fallback] = material_for(s, named, 0);
        const std::size_t first = out_.meshes.size();
        place_obj(mesh, {file_.file, n.pos, s.matrix, s.texture_matrix, materials}, out_.meshes);
        bool inherits = false, inherits_unmapped = false; // faces take the Material in effect
        for (std::size_t i = first; i < out_.meshes.size(); ++i) {
            Mesh& m = out_.meshes[i];
            m.name = named ? named->def_name : "";
            m.pos = n.pos;
            m.csg_operand = named && named->flags.use_csg;
            for (std::uint32_t id : m.triangle_materials)
                if (fallback && id == materials[*fallback])
                    inherits = true, inherits_unmapped |= m.texcoords.empty();
        }
        const NameFlags* f = named ? &named->flags : nullptr;
        if (f && (f->maps || f->ior || f->reflectivity || f->bump_scale) &&
            file_flags_warned_.insert(&n).second) {
            if (!inherits)
                warn(n.pos, "the material flags of " + in_quotes(named->def_name) +
                                " have no effect here: every face of " + mesh.source +
                                " has a material of its .mtl file, which is taken as written");
            else if (f->maps && inherits_unmapped)
                warn(n.pos, "the map flags of " + in_quotes(named->def_name) +
                                " need texture coordinates, and a group of " + mesh.source +
                                " without an .mtl material has no 'vt': its maps read one texel");
        }
        triangles_ += count;
        out_.stats.degenerate_faces += mesh.stats.degenerate_faces;
    }

    void add_area_light(const IvNode& n, const State& s, const IvNode* named) {
        const FaceSetContext ctx = face_set_context(n, s);
        const Polygons poly = face_set_polygons(ctx);
        if (poly.count() != 1 || poly.size(0) != 4)
            fail(n.pos,
                 "flag 'arealight' of " + in_quotes(named->def_name) +
                     ": an area light is one face of 4 vertices, this " +
                     std::string(n.type_name()) + " has " + std::to_string(poly.count()) + " face" +
                     (poly.count() == 1 ? "" : "s") +
                     (poly.count() ? " (the first of " + std::to_string(poly.size(0)) + " vertices)"
                                   : ""));
        const std::vector<float>& pts = s.coordinates->field("point").floats;
        Vec3 v[4];
        for (int k = 0; k < 4; ++k) {
            const std::uint32_t c = poly.coord[std::size_t(k)];
            v[k] = s.matrix.point({pts[3 * c], pts[3 * c + 1], pts[3 * c + 2]});
            if (!finite(v[k]))
                fail(n.pos, "area light vertex " + std::to_string(k) +
                                " overflows the float range in world space");
        }
        if (s.ordering == VertexOrdering::clockwise) std::swap(v[1], v[3]);
        Light light;
        light.kind = LightKind::area;
        light.name = named->def_name;
        light.pos = n.pos;
        light.corner = v[0];
        light.edge_u = v[1] - v[0];
        light.edge_v = v[3] - v[0];
        const float scale = std::fmax(length(light.edge_u), length(light.edge_v));
        if (!(length(cross(light.edge_u, light.edge_v)) > 0))
            fail(n.pos, "area light " + in_quotes(named->def_name) +
                            " has no area (its vertices "
                            "are on a line)");
        // Corner 2 must close the parallelogram, within what 6-digit text coordinates allow.
        if (length(light.corner + light.edge_u + light.edge_v - v[2]) > 1e-3f * scale)
            fail(n.pos, "area light " + in_quotes(named->def_name) +
                            ": its 4 vertices are not a parallelogram (v0 + (v1 - v0) + (v3 - v0) "
                            "must be v2)");
        static const float kZero[3] = {0, 0, 0};
        const float* e = material_value(s.material, "emissiveColor", 3, 0, kZero);
        light.colour = {e[0], e[1], e[2]};
        light.intensity = 1;
        if (e[0] == 0 && e[1] == 0 && e[2] == 0)
            warn(n.pos, "area light " + in_quotes(named->def_name) +
                            " has emissiveColor 0 0 0 in its Material and gives no light");
        out_.lights.push_back(light);
    }

    void check_colour(const IvNode& n, const char* field) const {
        const Vec3 c = n.get_vec3(field);
        if (!(c.x >= 0 && c.y >= 0 && c.z >= 0))
            fail(pos_of(n, field), std::string(n.type_name()) + " " + field +
                                       " has a negative component: colours are 0 or more");
    }

    Vec3 world_direction(const IvNode& n, const State& s, const char* field) const {
        const Vec3 d = s.matrix.linear(n.get_vec3(field));
        const float len = length(d);
        if (!(len > 0) || !std::isfinite(len))
            fail(pos_of(n, field), std::string(n.type_name()) + " " + field +
                                       " is zero (or degenerate under its transform): a light "
                                       "needs a direction");
        return d / len;
    }

    Vec3 world_point(const IvNode& n, const State& s, const char* field) const {
        const Vec3 p = s.matrix.point(n.get_vec3(field));
        if (!finite(p))
            fail(pos_of(n, field), std::string(n.type_name()) + " " + field +
                                       " overflows the float range in world space");
        return p;
    }

    void add_light(const IvNode& n, const State& s) {
        if (!n.get_int("on")) {
            ++out_.stats.lights_off;
            return;
        }
        Light light;
        light.pos = n.pos;
        const IvNode* named = named_for(n, s);
        light.name = named ? named->def_name : "";
        check_colour(n, "color");
        light.colour = n.get_vec3("color");
        light.intensity = n.get_float("intensity");
        if (!(light.intensity >= 0))
            fail(pos_of(n, "intensity"), std::string(n.type_name()) +
                                             " intensity must be 0 or more, found " +
                                             num(light.intensity));
        switch (n.kind()) {
        case NodeKind::point_light:
            light.kind = LightKind::point;
            light.position = world_point(n, s, "location");
            break;
        case NodeKind::directional_light:
            light.kind = LightKind::directional;
            light.direction = world_direction(n, s, "direction");
            break;
        default: {
            light.kind = LightKind::spot;
            light.position = world_point(n, s, "location");
            light.direction = world_direction(n, s, "direction");
            light.drop_off_rate = n.get_float("dropOffRate");
            light.cut_off_angle = n.get_float("cutOffAngle");
            if (!(light.drop_off_rate >= 0 && light.drop_off_rate <= 1))
                fail(pos_of(n, "dropOffRate"),
                     "SpotLight dropOffRate must be 0 to 1, found " + num(light.drop_off_rate));
            if (!(light.cut_off_angle >= 0 && light.cut_off_angle <= kPi))
                fail(pos_of(n, "cutOffAngle"), "SpotLight cutOffAngle must be 0 to pi radians, "
                                               "found " +
                                                   num(light.cut_off_angle));
            break;
        }
        }
        out_.lights.push_back(light);
    }

    void set_camera(const IvNode& n, const State& s) {
        if (out_.camera) {
            warn(n.pos, "a second PerspectiveCamera is ignored: the first, at " +
                            at(out_.camera->pos) + ", is used");
            return;
        }
        Camera c;
        c.pos = n.pos;
        c.height_angle = n.get_float("heightAngle");
        if (!(c.height_angle > 0 && c.height_angle < kPi))
            fail(pos_of(n, "heightAngle"), "PerspectiveCamera heightAngle must be between 0 and "
                                           "pi radians, found " +
                                               num(c.height_angle));
        c.aspect_ratio = n.get_float("aspectRatio");
        if (!(c.aspect_ratio > 0))
            fail(pos_of(n, "aspectRatio"), "PerspectiveCamera aspectRatio must be greater than "
                                           "0, found " +
                                               num(c.aspect_ratio));
        c.near_distance = n.get_float("nearDistance");
        c.far_distance = n.get_float("farDistance");
        c.focal_distance = n.get_float("focalDistance");
        // The camera looks down its -z with +y up, turned by orientation, then placed by the
        // transforms before it (SoPerspectiveCamera).
        const Affine r = rotation_of(n, "orientation");
        c.position = world_point(n, s, "position");
        const Vec3 f = s.matrix.linear(r.linear({0, 0, -1}));
        const Vec3 u = s.matrix.linear(r.linear({0, 1, 0}));
        c.forward = normalize(f);
        const Vec3 up = u - c.forward * dot(u, c.forward);
        c.up = normalize(up);
        if (!finite(c.forward) || !finite(c.up))
            fail(n.pos, "PerspectiveCamera orientation is degenerate under its transform");
        out_.camera = c;
    }

    const IvFile& file_;
    std::filesystem::path scene_dir_;
    const ReadLimits& limits_;
    const WarningSink& warn_;
    Description out_;
    std::map<MaterialKey, std::uint32_t> materials_;
    std::set<std::pair<const IvNode*, int>> missing_texture_warned_;
    std::set<const IvNode*> non_convex_warned_;
    std::set<const IvNode*> hidden_flags_warned_;
    std::set<const IvNode*> file_flags_warned_;
    std::map<std::string, ObjFile> obj_files_; ///< by resolved path
    std::size_t visits_ = 0;
    std::size_t triangles_ = 0;
};

} // namespace

Affine transform_matrix(const Vec3& translation, const Vec3& rotation_axis, float rotation_angle,
                        const Vec3& scale_factor, const Vec3& scale_axis, float scale_angle,
                        const Vec3& center) {
    const Affine so =
        scale_angle == 0 ? Affine::identity() : Affine::rotate(scale_axis, scale_angle);
    const Affine r =
        rotation_angle == 0 ? Affine::identity() : Affine::rotate(rotation_axis, rotation_angle);
    return Affine::translate(translation) * Affine::translate(center) * r * so *
           Affine::scale(scale_factor) * so.inverse() * Affine::translate(-center);
}

bool affine_from_inventor_matrix(const float m[16], Affine& out) {
    // Row vectors: x' = x m00 + y m10 + z m20 + m30, so row i of M is column i of the column-
    // vector matrix, and the last row is the translation.
    if (m[3] != 0 || m[7] != 0 || m[11] != 0 || m[15] == 0) return false;
    const float w = 1.0f / m[15];
    out.cx = Vec3{m[0], m[1], m[2]} * w;
    out.cy = Vec3{m[4], m[5], m[6]} * w;
    out.cz = Vec3{m[8], m[9], m[10]} * w;
    out.p = Vec3{m[12], m[13], m[14]} * w;
    return true;
}

Description convert_iv(const IvFile& file, const std::filesystem::path& scene_dir,
                       const ReadLimits& limits, const WarningSink& warn) {
    return Converter(file, scene_dir, limits, warn).run();
}

Description read_iv(std::string_view text, const std::string& file,
                    const std::filesystem::path& scene_dir, const ReadLimits& limits,
                    const WarningSink& warn) {
    const IvFile parsed = parse_iv(text, file, limits, warn);
    return convert_iv(parsed, scene_dir, limits, warn);
}

} // namespace pips::scene
