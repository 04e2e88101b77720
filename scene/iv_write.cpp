#include "scene/iv_write.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <optional>
#include <set>

#include "core/error.h"
#include "core/io/atomic_file.h"
#include "scene/name_flags.h"

namespace pips::scene {

namespace {

namespace fs = std::filesystem;

bool same(const Vec3& a, const Vec3& b) {
    return a.x == b.x && a.y == b.y && a.z == b.z;
}

/// Shortest "%.9g"-or-better text: 9 significant digits always give back the same float.
void put(std::string& out, float v) {
    char buf[32];
    const int n = std::snprintf(buf, sizeof buf, "%.9g", double(v));
    out.append(buf, std::size_t(n));
}

void put(std::string& out, const Vec3& v) {
    put(out, v.x);
    out += ' ';
    put(out, v.y);
    out += ' ';
    put(out, v.z);
}

std::string quoted(const std::string& s) {
    std::string q = "\"";
    for (char c : s) {
        if (c == '"' || c == '\\') q += '\\';
        q += c;
    }
    return q + "\"";
}

/// A flag number as the reader wants it: digits, 'p' for the point, digits; the fewest decimals
/// that read back as the same float (the reader parses with from_chars).
std::string flag_number(float v) {
    for (int decimals = 0; decimals <= 60; ++decimals) {
        char buf[96];
        const int n = std::snprintf(buf, sizeof buf, "%.*f", decimals, double(v));
        float back = 0;
        const auto r = std::from_chars(buf, buf + n, back);
        if (r.ec == std::errc() && back == v) {
            std::string s(buf, std::size_t(n));
            std::replace(s.begin(), s.end(), '.', 'p');
            return s;
        }
    }
    throw Error("cannot write the flag value " + std::to_string(v));
}

/// A valid Inventor name (a letter or '_', then letters, digits and '_').
std::string sanitize(const std::string& name) {
    std::string s;
    for (char c : name)
        s += (std::isalnum(static_cast<unsigned char>(c)) && static_cast<unsigned char>(c) < 128) ||
                     c == '_'
                 ? c
                 : '_';
    if (!s.empty() && std::isdigit(static_cast<unsigned char>(s[0]))) s = "n" + s;
    return s;
}

/// The name flags a material's data needs, and its textures: what one DEF name and one set of
/// Texture2 nodes can say for every material of a face set or shape.
struct Needs {
    std::uint8_t maps = 0, modulate = 0;
    bool use_csg = false, area_light = false;
    float ior = 1.5f;
    float bump_scale = 0.01f;  ///< the bumpscale flag, when a bump map is there to use it
    std::optional<float> refl; ///< grey reflectivity other than the specular colour
    Vec3 specular{0, 0, 0}, reflectivity{0, 0, 0};
    std::array<TextureMap, kMapSlots> maps_of;

    bool same_flags(const Needs& o) const {
        return maps == o.maps && modulate == o.modulate && ior == o.ior && refl == o.refl &&
               maps_of == o.maps_of && bump_scale == o.bump_scale;
    }
};

Needs needs_of(const Material& m, const std::string& who) {
    Needs n;
    for (int s = 0; s < kMapSlots; ++s) {
        const TextureMap& map = m.maps[std::size_t(s)];
        if (map.path.empty()) continue;
        const MapSlot slot = MapSlot(s);
        n.maps |= std::uint8_t(1u << s);
        if (slot == MapSlot::shininess && map.mode != MapMode::modulate)
            throw Error(who + ": a decal shininess map cannot be written (the format always "
                              "modulates shininess maps)");
        if (slot == MapSlot::bump && map.mode != MapMode::decal)
            throw Error(who + ": a modulated bump map cannot be written (bump maps have no mode)");
        if (map.mode == MapMode::opacity)
            throw Error(who + ": an opacity map (an OBJ map_d) cannot be written (the format's "
                              "transparency maps decal or modulate transparency)");
        if (map.mode == MapMode::modulate && slot != MapSlot::shininess)
            n.modulate |= std::uint8_t(1u << s);
        n.maps_of[std::size_t(s)] = map;
    }
    n.ior = m.index_of_refraction;
    n.bump_scale = m.bump_scale;
    if (n.bump_scale != 0.01f && !(n.bump_scale >= 0.0f && n.bump_scale <= 100.0f))
        throw Error(who + ": bump scale " + std::to_string(n.bump_scale) +
                    " cannot be written (the bumpscale flag takes 0 to 100)");
    if (n.ior != 1.5f && !(n.ior >= 1.0f && n.ior <= 10.0f))
        throw Error(who + ": index of refraction " + std::to_string(n.ior) +
                    " cannot be written (the ior flag takes 1 to 10)");
    n.specular = m.specular;
    n.reflectivity = m.reflectivity;
    if (!same(m.reflectivity, m.specular)) {
        const Vec3 r = m.reflectivity;
        if (!(r.x == r.y && r.y == r.z) || !(r.x >= 0 && r.x <= 1))
            throw Error(who + ": a reflectivity that is neither the specular colour nor a grey "
                              "of 0 to 1 cannot be written (the refl flag is one number)");
        n.refl = r.x;
    }
    return n;
}

/// `name` with the flag words `n` needs and without those its data contradicts; words that are
/// not flags stay as they are.
std::string flagged_name(const std::string& raw, const Needs& n) {
    const std::string name = sanitize(raw);
    std::vector<std::string> words;
    std::uint8_t maps_done = 0;
    bool csg_done = false, area_done = false, ior_done = false, refl_done = false,
         bump_done = false;
    const bool has_bump = (n.maps >> int(MapSlot::bump)) & 1;
    std::size_t start = 0;
    while (start <= name.size()) {
        std::size_t end = name.find('_', start);
        if (end == std::string::npos) end = name.size();
        const std::string word = name.substr(start, end - start);
        start = end + 1;
        if (word.empty()) continue;
        const NameFlags f = parse_name_flags("x_" + word, {});
        if (f.found.empty()) {
            std::string lower = word;
            for (char& c : lower) c = char(std::tolower(static_cast<unsigned char>(c)));
            const bool bad_value = (lower.rfind("ior", 0) == 0 && lower.size() > 3 &&
                                    std::isdigit(static_cast<unsigned char>(lower[3]))) ||
                                   (lower.rfind("refl", 0) == 0 && lower.size() > 4 &&
                                    std::isdigit(static_cast<unsigned char>(lower[4]))) ||
                                   (lower.rfind("bumpscale", 0) == 0 && lower.size() > 9 &&
                                    std::isdigit(static_cast<unsigned char>(lower[9])));
            if (!bad_value) words.push_back(word);
            continue;
        }
        bool keep = false;
        if (f.maps) {
            const int s = __builtin_ctz(f.maps);
            const MapSlot slot = MapSlot(s);
            const bool modulates =
                slot == MapSlot::shininess || (slot != MapSlot::bump && f.modulates(slot));
            const bool wants_modulate = slot == MapSlot::shininess || ((n.modulate >> s) & 1);
            keep = ((n.maps >> s) & 1) && !((maps_done >> s) & 1) && modulates == wants_modulate;
            if (keep) maps_done |= std::uint8_t(1u << s);
        } else if (f.use_csg) {
            keep = n.use_csg && !csg_done;
            csg_done = csg_done || keep;
        } else if (f.area_light) {
            keep = n.area_light && !area_done;
            area_done = area_done || keep;
        } else if (f.ior) {
            keep = *f.ior == n.ior && !ior_done;
            ior_done = ior_done || keep;
        } else if (f.bump_scale) {
            keep = has_bump && *f.bump_scale == n.bump_scale && !bump_done;
            bump_done = bump_done || keep;
        } else if (f.reflectivity) {
            const float v = *f.reflectivity;
            keep = same(n.reflectivity, {v, v, v}) && !refl_done;
            refl_done = refl_done || keep;
        }
        if (keep) words.push_back(word);
    }
    for (int s = 0; s < kMapSlots; ++s) {
        if (!((n.maps >> s) & 1) || ((maps_done >> s) & 1)) continue;
        const MapSlot slot = MapSlot(s);
        words.push_back(((n.modulate >> s) & 1) && slot != MapSlot::shininess
                            ? map_mode_flag(slot)
                            : std::string(map_flag(slot)));
    }
    if (n.use_csg && !csg_done) words.push_back("useCSG");
    if (n.area_light && !area_done) words.push_back("arealight");
    if (n.ior != 1.5f && !ior_done) words.push_back("ior" + flag_number(n.ior));
    if (n.refl && !refl_done) words.push_back("refl" + flag_number(*n.refl));
    if (has_bump && n.bump_scale != 0.01f && !bump_done)
        words.push_back("bumpscale" + flag_number(n.bump_scale));
    std::string out;
    for (const std::string& w : words) out += (out.empty() ? "" : "_") + w;
    if (!out.empty() && std::isdigit(static_cast<unsigned char>(out[0]))) out = "n" + out;
    return out;
}

class Writer {
public:
    Writer(const Description& d, const fs::path& iv_dir) : d_(d), iv_dir_(iv_dir) {}

    IvText run() {
        plan_names();
        out_ = "#Inventor V2.1 ascii\n# written by pips (scene/iv_write)\n";
        if (d_.camera) camera(*d_.camera);
        for (const Light& l : d_.lights) light(l);
        for (std::size_t i = 0; i < d_.meshes.size(); ++i) mesh(i);
        for (std::size_t i = 0; i < d_.shapes.size(); ++i) shape(i);
        IvText text;
        text.iv = std::move(out_);
        if (!d_.csg_trees.empty()) text.csg = csg();
        return text;
    }

private:
    // Names ----------------------------------------------------------------------------------

    void plan_names() {
        // Which objects the trees use: those must be (and only those may be) useCSG operands.
        std::map<std::pair<int, std::uint32_t>, int> uses;
        for (const CsgTree& t : d_.csg_trees)
            for (const CsgNode& n : t.nodes)
                if (n.op == CsgOp::leaf) {
                    const auto key = std::make_pair(int(n.operand.kind), n.operand.index);
                    const std::size_t count = n.operand.kind == ShapeRef::Kind::mesh
                                                  ? d_.meshes.size()
                                                  : d_.shapes.size();
                    if (n.operand.index >= count)
                        throw Error("CSG tree '" + t.name + "' names a " +
                                    (n.operand.kind == ShapeRef::Kind::mesh ? "mesh" : "shape") +
                                    " that does not exist (" + std::to_string(n.operand.index) +
                                    ")");
                    if (++uses[key] > 1)
                        throw Error("CSG tree '" + t.name +
                                    "' uses an object that is already an operand: the .csg format "
                                    "lets each object enter the trees once");
                }
        auto operand = [&](ShapeRef::Kind k, std::size_t i, bool flagged, const std::string& who) {
            const bool used = uses.count({int(k), std::uint32_t(i)}) > 0;
            if (flagged && !used)
                throw Error(who + " is a CSG operand that no tree uses; the .csg format has no way "
                                  "to say that");
            return used;
        };
        mesh_names_.resize(d_.meshes.size());
        mesh_csg_.resize(d_.meshes.size());
        for (std::size_t i = 0; i < d_.meshes.size(); ++i) {
            const Mesh& m = d_.meshes[i];
            const std::string who = "mesh " + std::to_string(i) + " '" + m.name + "'";
            mesh_csg_[i] = operand(ShapeRef::Kind::mesh, i, m.csg_operand, who);
            Needs n = mesh_needs(m, who);
            n.use_csg = mesh_csg_[i];
            mesh_names_[i] = object_name(m.name, first_material_name(m), n, "mesh", i);
        }
        shape_names_.resize(d_.shapes.size());
        shape_csg_.resize(d_.shapes.size());
        for (std::size_t i = 0; i < d_.shapes.size(); ++i) {
            const Shape& s = d_.shapes[i];
            const std::string who = "shape " + std::to_string(i) + " '" + s.name + "'";
            shape_csg_[i] = operand(ShapeRef::Kind::shape, i, s.csg_operand, who);
            Needs n = shape_needs(s, who);
            n.use_csg = shape_csg_[i];
            const std::string mat = s.part_materials[0] < d_.materials.size()
                                        ? d_.materials[s.part_materials[0]].name
                                        : "";
            shape_names_[i] = object_name(s.name, mat, n, "shape", i);
        }
    }

    std::string first_material_name(const Mesh& m) const {
        if (!m.triangle_materials.empty() && m.triangle_materials[0] < d_.materials.size())
            return d_.materials[m.triangle_materials[0]].name;
        return "";
    }

    /// The DEF name of a mesh or shape: its own name (else its material's) with the flags its
    /// data needs, unique among CSG operands; empty when it has no name and needs none.
    std::string object_name(const std::string& own, const std::string& material, const Needs& n,
                            const char* kind, std::size_t index) {
        std::string name = flagged_name(own.empty() ? material : own, n);
        const bool needs_flags = n.maps || n.use_csg || n.ior != 1.5f || n.refl;
        if (!needs_flags && (own.empty() && material.empty())) return "";
        if (name.empty()) name = flagged_name(std::string(kind) + std::to_string(index), n);
        if (n.use_csg) {
            std::string unique = name;
            for (int k = 2; taken_.count(unique); ++k) unique = name + "_" + std::to_string(k);
            name = unique;
            taken_.insert(name);
        }
        return name;
    }

    /// The materials of a mesh in order of first use, checked to share one name's flags.
    std::vector<std::uint32_t> mesh_materials(const Mesh& m) const {
        std::vector<std::uint32_t> ids;
        for (std::uint32_t id : m.triangle_materials)
            if (std::find(ids.begin(), ids.end(), id) == ids.end()) ids.push_back(id);
        for (std::uint32_t id : ids)
            if (id >= d_.materials.size())
                throw Error("mesh '" + m.name + "' names material " + std::to_string(id) +
                            ", which does not exist");
        return ids;
    }

    Needs common_needs(const std::vector<std::uint32_t>& ids, const std::string& who) const {
        if (ids.empty()) return {};
        const Needs first = needs_of(d_.materials[ids[0]], who);
        for (std::uint32_t id : ids)
            if (!needs_of(d_.materials[id], who).same_flags(first))
                throw Error(who + " has materials that differ in name flags or textures ('" +
                            d_.materials[ids[0]].name + "', '" + d_.materials[id].name +
                            "'): one face set or shape has one DEF name and one set of textures");
        return first;
    }

    Needs mesh_needs(const Mesh& m, const std::string& who) const {
        return common_needs(mesh_materials(m), who);
    }

    std::vector<std::uint32_t> shape_material_values(const Shape& s) const {
        const int parts = s.kind == ShapeKind::cube ? 6 : s.kind == ShapeKind::cylinder ? 3 : 1;
        std::vector<std::uint32_t> v(s.part_materials.begin(), s.part_materials.begin() + parts);
        if (std::all_of(v.begin(), v.end(), [&](std::uint32_t x) { return x == v[0]; }))
            v.resize(1);
        for (std::uint32_t id : v)
            if (id >= d_.materials.size())
                throw Error("shape '" + s.name + "' names material " + std::to_string(id) +
                            ", which does not exist");
        return v;
    }

    Needs shape_needs(const Shape& s, const std::string& who) const {
        return common_needs(shape_material_values(s), who);
    }

    // Nodes ----------------------------------------------------------------------------------

    void material_node(const std::vector<std::uint32_t>& ids) {
        if (ids.empty()) return;
        auto colours = [&](const char* field, Vec3 Material::*member) {
            out_ += "  ";
            out_ += field;
            out_ += " [";
            for (std::size_t i = 0; i < ids.size(); ++i) {
                out_ += i ? ", " : " ";
                put(out_, d_.materials[ids[i]].*member);
            }
            out_ += " ]\n";
        };
        auto scalars = [&](const char* field, float Material::*member) {
            out_ += "  ";
            out_ += field;
            out_ += " [";
            for (std::size_t i = 0; i < ids.size(); ++i) {
                out_ += i ? ", " : " ";
                put(out_, d_.materials[ids[i]].*member);
            }
            out_ += " ]\n";
        };
        out_ += " Material {\n";
        colours("ambientColor", &Material::ambient);
        colours("diffuseColor", &Material::diffuse);
        colours("specularColor", &Material::specular);
        colours("emissiveColor", &Material::emissive);
        scalars("shininess", &Material::shininess);
        scalars("transparency", &Material::transparency);
        out_ += " }\n";
    }

    std::string texture_path(const std::string& p) const {
        if (iv_dir_.empty()) return p;
        const fs::path abs = fs::absolute(fs::path(p)).lexically_normal();
        const fs::path base = fs::absolute(iv_dir_).lexically_normal();
        const fs::path rel = abs.lexically_relative(base);
        return rel.empty() ? abs.string() : rel.string();
    }

    /// One Texture2 per map slot, its DEF name flagged for that slot only.
    void texture_nodes(const Needs& n) {
        static const char* kWrap[] = {"REPEAT", "CLAMP"};
        for (int s = 0; s < kMapSlots; ++s) {
            if (!((n.maps >> s) & 1)) continue;
            const TextureMap& map = n.maps_of[std::size_t(s)];
            const MapSlot slot = MapSlot(s);
            out_ += " DEF ";
            out_ += to_string(slot);
            out_ += "Tex_";
            out_ += map_flag(slot);
            out_ += " Texture2 { filename " + quoted(texture_path(map.path)) + " wrapS " +
                    kWrap[int(map.wrap_s)] + " wrapT " + kWrap[int(map.wrap_t)] + " }\n";
        }
    }

    void def(const std::string& name) {
        if (!name.empty()) out_ += "DEF " + name + " ";
    }

    void mesh(std::size_t index) {
        const Mesh& m = d_.meshes[index];
        const std::vector<std::uint32_t> ids = mesh_materials(m);
        const Needs n = mesh_needs(m, "mesh '" + m.name + "'");
        out_ += "Separator {\n";
        material_node(ids);
        if (ids.size() > 1) out_ += " MaterialBinding { value PER_FACE_INDEXED }\n";
        texture_nodes(n);
        out_ += std::string(" ShapeHints { vertexOrdering COUNTERCLOCKWISE shapeType ") +
                (m.solid ? "SOLID" : "UNKNOWN_SHAPE_TYPE") + " creaseAngle 0 }\n";
        out_ += " Coordinate3 { point [\n";
        for (const Vec3& p : m.positions) {
            out_ += "  ";
            put(out_, p);
            out_ += ",\n";
        }
        out_ += " ] }\n";
        const bool normals = !m.normals.empty() && m.normal_indices.size() == m.triangles.size();
        if (normals) {
            out_ += " Normal { vector [\n";
            for (const Vec3& v : m.normals) {
                out_ += "  ";
                put(out_, v);
                out_ += ",\n";
            }
            out_ += " ] }\n NormalBinding { value PER_VERTEX_INDEXED }\n";
        }
        const bool uvs = !m.texcoords.empty() && m.texcoord_indices.size() == m.triangles.size();
        if (uvs) {
            out_ += " TextureCoordinate2 { point [\n";
            for (const Vec2& t : m.texcoords) {
                out_ += "  ";
                put(out_, t.x);
                out_ += ' ';
                put(out_, t.y);
                out_ += ",\n";
            }
            out_ += " ] }\n";
        }
        out_ += " ";
        def(mesh_names_[index]);
        out_ += "IndexedFaceSet {\n";
        auto indices = [&](const char* field, const std::vector<std::array<std::uint32_t, 3>>& t) {
            out_ += "  ";
            out_ += field;
            out_ += " [";
            for (std::size_t i = 0; i < t.size(); ++i) {
                out_ += (i % 8 == 0) ? "\n   " : " ";
                out_ += std::to_string(t[i][0]) + ", " + std::to_string(t[i][1]) + ", " +
                        std::to_string(t[i][2]) + ", -1,";
            }
            out_ += " ]\n";
        };
        indices("coordIndex", m.triangles);
        if (normals) indices("normalIndex", m.normal_indices);
        if (uvs) indices("textureCoordIndex", m.texcoord_indices);
        if (ids.size() > 1) {
            out_ += "  materialIndex [";
            for (std::size_t i = 0; i < m.triangle_materials.size(); ++i) {
                out_ += (i % 20 == 0) ? "\n   " : " ";
                const auto local = std::find(ids.begin(), ids.end(), m.triangle_materials[i]);
                out_ += std::to_string(local - ids.begin()) + ",";
            }
            out_ += " ]\n";
        }
        out_ += " }\n}\n";
    }

    void matrix_node(const Affine& a) {
        // Inventor's row vectors: the rows are the columns of the column-vector matrix, the
        // translation is the last row.
        out_ += " MatrixTransform { matrix\n  ";
        put(out_, a.cx);
        out_ += " 0\n  ";
        put(out_, a.cy);
        out_ += " 0\n  ";
        put(out_, a.cz);
        out_ += " 0\n  ";
        put(out_, a.p);
        out_ += " 1 }\n";
    }

    void shape(std::size_t index) {
        const Shape& s = d_.shapes[index];
        const std::vector<std::uint32_t> ids = shape_material_values(s);
        const Needs n = shape_needs(s, "shape '" + s.name + "'");
        out_ += "Separator {\n";
        material_node(ids);
        if (ids.size() > 1) out_ += " MaterialBinding { value PER_PART }\n";
        texture_nodes(n);
        if (!(s.uv == TexTransform{})) {
            if (s.uv.b != 0 || s.uv.d != 0)
                throw Error("shape '" + s.name +
                            "': a texture transform with rotation or shear cannot be written "
                            "exactly");
            out_ += " Texture2Transform { translation ";
            put(out_, s.uv.c);
            out_ += ' ';
            put(out_, s.uv.f);
            out_ += " scaleFactor ";
            put(out_, s.uv.a);
            out_ += ' ';
            put(out_, s.uv.e);
            out_ += " }\n";
        }
        matrix_node(s.object_to_world);
        out_ += " ";
        def(shape_names_[index]);
        switch (s.kind) {
        case ShapeKind::sphere:
            out_ += "Sphere { radius ";
            put(out_, s.radius);
            out_ += " }\n";
            break;
        case ShapeKind::cylinder: {
            out_ += "Cylinder { radius ";
            put(out_, s.radius);
            out_ += " height ";
            put(out_, s.height);
            if ((s.cylinder_parts & kCylinderAll) == 0)
                throw Error("cylinder '" + s.name + "' has no parts: the format cannot say so");
            if (s.cylinder_parts != kCylinderAll) {
                std::string parts;
                if (s.cylinder_parts & kCylinderSides) parts += "SIDES";
                if (s.cylinder_parts & kCylinderTop)
                    parts += std::string(parts.empty() ? "" : " | ") + "TOP";
                if (s.cylinder_parts & kCylinderBottom)
                    parts += std::string(parts.empty() ? "" : " | ") + "BOTTOM";
                out_ += " parts ( " + parts + " )";
            }
            out_ += " }\n";
            break;
        }
        case ShapeKind::cube:
            out_ += "Cube { width ";
            put(out_, s.size.x);
            out_ += " height ";
            put(out_, s.size.y);
            out_ += " depth ";
            put(out_, s.size.z);
            out_ += " }\n";
            break;
        }
        out_ += "}\n";
    }

    void camera(const Camera& c) {
        // The camera looks down its -z with +y up; a MatrixTransform whose z column is -forward
        // and y column is up turns it without the rounding of an axis-angle orientation.
        out_ += "Separator {\n";
        Affine a;
        a.cz = -c.forward;
        a.cy = c.up;
        a.cx = cross(c.up, a.cz);
        a.p = c.position;
        matrix_node(a);
        out_ += " PerspectiveCamera {\n  position 0 0 0\n  orientation 0 0 1 0\n  heightAngle ";
        put(out_, c.height_angle);
        out_ += "\n  aspectRatio ";
        put(out_, c.aspect_ratio);
        out_ += "\n  nearDistance ";
        put(out_, c.near_distance);
        out_ += "\n  farDistance ";
        put(out_, c.far_distance);
        out_ += "\n  focalDistance ";
        put(out_, c.focal_distance);
        out_ += "\n }\n}\n";
    }

    void light(const Light& l) {
        if (l.kind == LightKind::area) {
            Needs n;
            n.area_light = true;
            std::string name = flagged_name(l.name, n);
            out_ += "Separator {\n Material { emissiveColor ";
            put(out_, l.colour * l.intensity);
            out_ +=
                " }\n ShapeHints { vertexOrdering COUNTERCLOCKWISE }\n Coordinate3 { point [\n  ";
            const Vec3 v1 = l.corner + l.edge_u;
            put(out_, l.corner);
            out_ += ",\n  ";
            put(out_, v1);
            out_ += ",\n  ";
            put(out_, v1 + l.edge_v);
            out_ += ",\n  ";
            put(out_, l.corner + l.edge_v);
            out_ += " ] }\n ";
            def(name);
            out_ += "FaceSet { numVertices 4 }\n}\n";
            return;
        }
        out_ += "Separator {\n ";
        def(flagged_name(l.name, {}));
        switch (l.kind) {
        case LightKind::point:
            out_ += "PointLight {";
            break;
        case LightKind::directional:
            out_ += "DirectionalLight {";
            break;
        default:
            out_ += "SpotLight {";
            break;
        }
        out_ += "\n  intensity ";
        put(out_, l.intensity);
        out_ += "\n  color ";
        put(out_, l.colour);
        if (l.kind != LightKind::directional) {
            out_ += "\n  location ";
            put(out_, l.position);
        }
        if (l.kind != LightKind::point) {
            out_ += "\n  direction ";
            put(out_, l.direction);
        }
        if (l.kind == LightKind::spot) {
            out_ += "\n  dropOffRate ";
            put(out_, l.drop_off_rate);
            out_ += "\n  cutOffAngle ";
            put(out_, l.cut_off_angle);
        }
        out_ += "\n }\n}\n";
    }

    // The .csg file ------------------------------------------------------------------------

    std::string csg() {
        std::string text = "# CSG trees of the scene beside this file (written by pips)\n";
        std::set<std::string> tree_names;
        for (std::size_t ti = 0; ti < d_.csg_trees.size(); ++ti) {
            const CsgTree& t = d_.csg_trees[ti];
            if (t.nodes.empty()) throw Error("CSG tree '" + t.name + "' is empty");
            std::string base = sanitize(t.name);
            if (base.empty()) base = "tree" + std::to_string(ti);
            std::string name = base;
            for (int k = 2; taken_.count(name) || tree_names.count(name); ++k)
                name = base + "_" + std::to_string(k);
            tree_names.insert(name);
            text += name + " =";
            expression(t, 0, text, 0);
            text += "\n";
        }
        return text;
    }

    void expression(const CsgTree& t, int index, std::string& text, int depth) {
        if (index < 0 || std::size_t(index) >= t.nodes.size() || depth > 100000)
            throw Error("CSG tree '" + t.name + "' is malformed (a node index out of range)");
        const CsgNode& n = t.nodes[std::size_t(index)];
        switch (n.op) {
        case CsgOp::leaf:
            text += ' ';
            text += n.operand.kind == ShapeRef::Kind::mesh ? mesh_names_[n.operand.index]
                                                           : shape_names_[n.operand.index];
            return;
        case CsgOp::unite:
            text += " +";
            break;
        case CsgOp::subtract:
            text += " -";
            break;
        case CsgOp::intersect:
            text += " &";
            break;
        }
        expression(t, n.left, text, depth + 1);
        expression(t, n.right, text, depth + 1);
    }

    const Description& d_;
    fs::path iv_dir_;
    std::string out_;
    std::vector<std::string> mesh_names_, shape_names_;
    std::vector<bool> mesh_csg_, shape_csg_;
    std::set<std::string> taken_; ///< names of CSG operands
};

void write_text(const fs::path& path, const std::string& text) {
    write_atomically(path.string(), [&](const std::string& temp) {
        std::ofstream f(temp, std::ios::binary);
        f << text;
        f.close();
        if (!f) throw Error("cannot write '" + path.string() + "'");
    });
}

} // namespace

IvText write_iv(const Description& d, const std::filesystem::path& iv_dir) {
    return Writer(d, iv_dir).run();
}

std::filesystem::path csg_path_for(const std::filesystem::path& iv_path) {
    return std::filesystem::path(iv_path).replace_extension(".csg");
}

void save_scene(const Description& d, const std::filesystem::path& iv_path) {
    const IvText text = write_iv(d, iv_path.parent_path());
    const fs::path csg = csg_path_for(iv_path);
    std::error_code ec;
    if (!text.csg.empty())
        write_text(csg, text.csg);
    else if (fs::exists(csg, ec))
        write_text(csg, "# no CSG trees (written by pips)\n");
    write_text(iv_path, text.iv);
}

std::string name_flag_number(float v) {
    return flag_number(v);
}

Vec3 stable_unit(const Vec3& v) {
    Vec3 u = v / length(v);
    for (int i = 0; i < 8; ++i) {
        const Vec3 w = u / length(u);
        if (same(w, u)) break;
        u = w;
    }
    return u;
}

Vec3 stable_up(const Vec3& forward, const Vec3& up) {
    Vec3 u = up;
    for (int i = 0; i < 8; ++i) {
        const Vec3 w = normalize(u - forward * dot(u, forward));
        if (same(w, u)) break;
        u = w;
    }
    return u;
}

Vec3 stable_edge(const Vec3& corner, const Vec3& edge) {
    Vec3 e = edge;
    for (int i = 0; i < 4; ++i) {
        const Vec3 back = (corner + e) - corner;
        if (same(back, e)) break;
        e = back;
    }
    return e;
}

} // namespace pips::scene
