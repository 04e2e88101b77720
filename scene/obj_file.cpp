#include "scene/obj_file.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <map>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include <tiny_obj_loader.h>

#include "core/error.h"
#include "scene/load.h"

namespace pips::scene {

namespace fs = std::filesystem;

namespace {

/// Where the file's statements are, by line: tinyobjloader keeps no line numbers, so errors
/// about a face or a vertex find theirs here. Lines end as tinyobjloader ends them (\n, \r\n or
/// \r), and a NUL ends a line's text as it does there.
struct ObjLines {
    struct Face {
        int line = 0;
        int corners = 0;
    };
    std::vector<Face> faces;    ///< faces of 3 or more corners, in file order
    std::vector<int> vertices;  ///< line of each 'v'
    std::vector<int> normals;   ///< of each 'vn'
    std::vector<int> texcoords; ///< of each 'vt'
    int degenerate_faces = 0;   ///< 'f' lines of fewer than 3 corners (tinyobjloader drops them)
};

ObjLines scan_lines(std::string_view text) {
    ObjLines lines;
    int number = 0;
    std::size_t at = 0;
    while (at < text.size()) {
        std::size_t end = text.find_first_of("\r\n", at);
        if (end == std::string_view::npos) end = text.size();
        std::string_view line = text.substr(at, end - at);
        at =
            end < text.size() && text[end] == '\r' && end + 1 < text.size() && text[end + 1] == '\n'
                ? end + 2
                : end + 1;
        ++number;
        line = line.substr(0, line.find('\0'));
        const std::size_t first = line.find_first_not_of(" \t");
        if (first == std::string_view::npos) continue;
        line.remove_prefix(first);
        const auto space = [&](std::size_t i) {
            return i < line.size() && (line[i] == ' ' || line[i] == '\t');
        };
        if (line[0] == 'f' && space(1)) {
            int corners = 0;
            for (std::size_t i = 1; i < line.size();) {
                const std::size_t word = line.find_first_not_of(" \t\r", i);
                if (word == std::string_view::npos) break;
                ++corners;
                i = line.find_first_of(" \t\r", word);
                if (i == std::string_view::npos) break;
            }
            if (corners >= 3)
                lines.faces.push_back({number, corners});
            else
                ++lines.degenerate_faces;
        } else if (line[0] == 'v' && space(1)) {
            lines.vertices.push_back(number);
        } else if (line[0] == 'v' && line.size() > 1 && line[1] == 'n' && space(2)) {
            lines.normals.push_back(number);
        } else if (line[0] == 'v' && line.size() > 1 && line[1] == 't' && space(2)) {
            lines.texcoords.push_back(number);
        }
    }
    return lines;
}

/// Reads each .mtl file an mtllib line names, from the OBJ file's folder, through our own file
/// reading (so that a folder or an unreadable file says why); a missing one is a warning.
class MtlFiles final : public tinyobj::MaterialReader {
public:
    MtlFiles(fs::path folder, std::string obj, const WarningSink& warn)
        : folder_(std::move(folder)), obj_(std::move(obj)), warn_(warn) {}

    bool operator()(const std::string& name, std::vector<tinyobj::material_t>* materials,
                    std::map<std::string, int>* names, std::string* warn,
                    std::string* err) override {
        std::string bytes;
        try {
            // Regular files only: a name such as /dev/zero would never end.
            const fs::path path = folder_ / name;
            std::error_code ec;
            if (fs::exists(path, ec) && !fs::is_regular_file(path, ec) &&
                !fs::is_directory(path, ec))
                throw Error("cannot read '" + path.string() + "': not a regular file");
            bytes = read_file_bytes(path);
        } catch (const Error& e) {
            if (warn_) warn_({obj_, {}, std::string(e.what()) + "; default materials used"});
            return false;
        }
        std::istringstream in(bytes);
        tinyobj::LoadMtl(names, materials, &in, warn, err);
        ++files_read;
        return true;
    }

    int files_read = 0;

private:
    fs::path folder_;
    std::string obj_;
    const WarningSink& warn_;
};

/// tinyobjloader's error, as one line: the file, the line it names (if any) and what it says,
/// in our words where we know the message.
[[noreturn]] void fail_parse(const std::string& file, const std::string& err) {
    std::string what = err.substr(0, err.find('\n'));
    int line = 0;
    if (const std::size_t l = what.rfind("line "); l != std::string::npos)
        line = std::atoi(what.c_str() + l + 5);
    if (what.find("`f' line") != std::string::npos)
        what = "a face corner is 0 or not a number (OBJ counts vertices from 1)";
    else if (what.empty())
        what = "not a readable OBJ file";
    if (line > 0) fail_at(file, {line, 1}, what);
    throw Error(file + ": " + what);
}

Vec3 colour(const float c[3]) {
    return {c[0], c[1], c[2]};
}

bool finite(const Vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

/// A texture map's file, resolved against the OBJ file's folder (exporters on Windows write
/// backslashes).
TextureMap texture(const std::string& name, const tinyobj::texture_option_t& options,
                   const fs::path& folder, MapMode mode) {
    TextureMap map;
    if (name.empty()) return map;
    std::string path = name;
    std::replace(path.begin(), path.end(), '\\', '/');
    map.path = (folder / path).string();
    map.mode = mode;
    if (options.clamp) map.wrap_s = map.wrap_t = Wrap::clamp;
    return map;
}

/// An .mtl material as ours: Kd, Ks, Ke, Ns (0..1000, ours 0..1 of 128), d (opacity), Ni, the
/// mirror weight Ks for the illumination models with reflection (3 to 7), map_Kd and map_Ks
/// modulating their colours, map_bump with its -bm.
Material material(const tinyobj::material_t& m, const fs::path& folder, const std::string& file) {
    Material out;
    out.name = m.name;
    out.diffuse = colour(m.diffuse);
    out.specular = colour(m.specular);
    out.emissive = colour(m.emission);
    for (const Vec3& c : {out.diffuse, out.specular, out.emissive})
        if (!finite(c) || c.x < 0 || c.y < 0 || c.z < 0)
            throw Error(file + ": material '" + m.name +
                        "' has a colour that is negative or not finite");
    if (!std::isfinite(m.shininess) || !std::isfinite(m.dissolve) || !std::isfinite(m.ior))
        throw Error(file + ": material '" + m.name + "' has an Ns, d or Ni that is not finite");
    out.shininess = std::clamp(m.shininess / 128.0f, 0.0f, 1.0f);
    out.transparency = std::clamp(1.0f - m.dissolve, 0.0f, 1.0f);
    if (m.ior > 0.0f) out.index_of_refraction = m.ior;
    if (m.illum >= 3 && m.illum <= 7) out.reflectivity = out.specular;
    out.maps[std::size_t(MapSlot::diffuse)] =
        texture(m.diffuse_texname, m.diffuse_texopt, folder, MapMode::modulate);
    out.maps[std::size_t(MapSlot::specular)] =
        texture(m.specular_texname, m.specular_texopt, folder, MapMode::modulate);
    out.maps[std::size_t(MapSlot::bump)] =
        texture(m.bump_texname, m.bump_texopt, folder, MapMode::modulate);
    if (!m.bump_texname.empty() && std::isfinite(m.bump_texopt.bump_multiplier))
        out.bump_scale *= m.bump_texopt.bump_multiplier;
    return out;
}

/// One OBJ shape's faces as a Mesh with its own compacted vertex lists.
class MeshBuilder {
public:
    MeshBuilder(const tinyobj::attrib_t& attrib, const std::string& file)
        : attrib_(attrib), file_(file), position_slot_(attrib.vertices.size() / 3, -1),
          normal_slot_(attrib.normals.size() / 3, -1),
          texcoord_slot_(attrib.texcoords.size() / 2, -1) {}

    /// corners: the face's indices; line: where it is written.
    void add_face(const tinyobj::index_t* corners, int count, int line, std::uint32_t material) {
        std::uint32_t p[3], n[3], t[3];
        bool normals = true, texcoords = true;
        for (int c = 0; c < count; ++c) check(corners[c], line);
        for (int c = 0; c < count; ++c) {
            normals &= corners[c].normal_index >= 0;
            texcoords &= corners[c].texcoord_index >= 0;
        }
        all_normals_ &= normals;
        all_texcoords_ &= texcoords;
        const auto slot = [](std::vector<std::int64_t>& slots, std::vector<std::uint32_t>& used,
                             int index) {
            std::int64_t& s = slots[std::size_t(index)];
            if (s < 0) {
                s = std::int64_t(used.size());
                used.push_back(std::uint32_t(index));
            }
            return std::uint32_t(s);
        };
        // Fan from the first corner, as the .iv reader triangulates polygons.
        for (int c = 1; c + 1 < count; ++c) {
            const int fan[3] = {0, c, c + 1};
            for (int k = 0; k < 3; ++k) {
                const tinyobj::index_t& i = corners[fan[k]];
                p[k] = slot(position_slot_, positions_, i.vertex_index);
                n[k] = normals ? slot(normal_slot_, normals_, i.normal_index) : 0;
                t[k] = texcoords ? slot(texcoord_slot_, texcoords_, i.texcoord_index) : 0;
            }
            mesh_.triangles.push_back({p[0], p[1], p[2]});
            mesh_.normal_indices.push_back({n[0], n[1], n[2]});
            mesh_.texcoord_indices.push_back({t[0], t[1], t[2]});
            mesh_.triangle_materials.push_back(material);
        }
        if (mesh_.pos.line == 0) mesh_.pos = {line, 1};
    }

    /// The mesh, with normals and texture coordinates only where every corner has them (and the
    /// normals can be made unit length).
    Mesh finish(std::string name) {
        mesh_.name = std::move(name);
        for (std::uint32_t v : positions_)
            mesh_.positions.push_back({attrib_.vertices[3 * v], attrib_.vertices[3 * v + 1],
                                       attrib_.vertices[3 * v + 2]});
        if (all_normals_)
            for (std::uint32_t v : normals_) {
                const Vec3 n{attrib_.normals[3 * v], attrib_.normals[3 * v + 1],
                             attrib_.normals[3 * v + 2]};
                const float length = std::sqrt(dot(n, n));
                if (!(length > 0.0f) || !std::isfinite(length)) {
                    all_normals_ = false;
                    break;
                }
                mesh_.normals.push_back(n * (1.0f / length));
            }
        if (all_texcoords_)
            for (std::uint32_t v : texcoords_) {
                const Vec2 t{attrib_.texcoords[2 * v], attrib_.texcoords[2 * v + 1]};
                if (!std::isfinite(t.x) || !std::isfinite(t.y)) {
                    all_texcoords_ = false;
                    break;
                }
                mesh_.texcoords.push_back(t);
            }
        if (!all_normals_) mesh_.normals.clear(), mesh_.normal_indices.clear();
        if (!all_texcoords_) mesh_.texcoords.clear(), mesh_.texcoord_indices.clear();
        return std::move(mesh_);
    }

private:
    void check(const tinyobj::index_t& i, int line) const {
        const auto outside = [&](int index, std::size_t count, bool optional, const char* what) {
            if ((optional && index == -1) || (index >= 0 && std::size_t(index) < count)) return;
            fail_at(file_, {line, 1},
                    std::string("a face names a ") + what + " outside the " +
                        std::to_string(count) + " written before it");
        };
        outside(i.vertex_index, position_slot_.size(), false, "vertex");
        outside(i.normal_index, normal_slot_.size(), true, "normal");
        outside(i.texcoord_index, texcoord_slot_.size(), true, "texture coordinate");
    }

    const tinyobj::attrib_t& attrib_;
    const std::string& file_;
    std::vector<std::int64_t> position_slot_, normal_slot_, texcoord_slot_;
    std::vector<std::uint32_t> positions_, normals_, texcoords_;
    bool all_normals_ = true, all_texcoords_ = true;
    Mesh mesh_;
};

} // namespace

bool is_obj_path(const fs::path& path) {
    std::string ext = path.extension().string();
    for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    return ext == ".obj";
}

Description load_obj(const fs::path& path, const WarningSink& warn, const ReadLimits& limits) {
    return read_obj(read_file_bytes(path), path.string(), path.parent_path(), warn, limits);
}

Description read_obj(std::string_view text, const std::string& file, const fs::path& folder,
                     const WarningSink& warn, const ReadLimits& limits) {
    const ObjLines lines = scan_lines(text);
    // Bounded before tinyobjloader stores anything: each face of n corners is n - 2 triangles.
    std::size_t triangles = 0;
    for (const ObjLines::Face& f : lines.faces) triangles += std::size_t(f.corners - 2);
    if (triangles > limits.max_triangles)
        throw Error(file + ": " + std::to_string(triangles) + " triangles, more than the " +
                    std::to_string(limits.max_triangles) + " a scene may hold");

    tinyobj::attrib_t attrib;
    std::vector<tinyobj::shape_t> shapes;
    std::vector<tinyobj::material_t> materials;
    std::string warnings, err;
    MtlFiles mtl(folder, file, warn);
    std::istringstream in{std::string(text)};
    // Polygons stay whole (triangulate false): they are fanned below, as the .iv reader does.
    if (!tinyobj::LoadObj(&attrib, &shapes, &materials, &warnings, &err, &in, &mtl, false))
        fail_parse(file, err);

    for (std::size_t v = 0; v < attrib.vertices.size(); ++v)
        if (!std::isfinite(attrib.vertices[v])) {
            const std::size_t i = v / 3;
            const int line = i < lines.vertices.size() ? lines.vertices[i] : 0;
            const std::string what = "vertex " + std::to_string(i + 1) + " is not finite";
            if (line > 0) fail_at(file, {line, 1}, what);
            throw Error(file + ": " + what);
        }
    // Warnings tinyobjloader words for itself, but for those our checks replace.
    if (warn) {
        std::istringstream w(warnings);
        for (std::string line; std::getline(w, line);) {
            if (line.empty() || line == "." || line.rfind("Degenerated face", 0) == 0 ||
                line.rfind("Vertex", 0) == 0 || line.rfind("Failed to load material", 0) == 0 ||
                line.rfind("Face with invalid", 0) == 0)
                continue;
            warn({file, {}, line});
        }
    }

    Description d;
    d.source = file;
    for (const tinyobj::material_t& m : materials) d.materials.push_back(material(m, folder, file));
    const std::uint32_t default_material = std::uint32_t(d.materials.size());
    bool uses_default = false;

    // The faces in file order, shape by shape: the scan's counts are the corners of each (the
    // loader's own per-face counts are bytes, which a face of 256 corners would wrap).
    std::size_t face = 0, total_corners = 0;
    for (const ObjLines::Face& f : lines.faces) total_corners += std::size_t(f.corners);
    std::size_t loaded_corners = 0;
    for (const tinyobj::shape_t& s : shapes) loaded_corners += s.mesh.indices.size();
    if (loaded_corners != total_corners)
        throw Error(file + ": the faces could not be read consistently (" +
                    std::to_string(loaded_corners) + " corners loaded, " +
                    std::to_string(total_corners) + " written)");
    for (const tinyobj::shape_t& s : shapes) {
        if (s.mesh.indices.empty()) continue;
        MeshBuilder mesh(attrib, file);
        std::size_t corner = 0, shape_face = 0;
        while (corner < s.mesh.indices.size()) {
            const ObjLines::Face& f = lines.faces[face++];
            const int id =
                shape_face < s.mesh.material_ids.size() ? s.mesh.material_ids[shape_face] : -1;
            ++shape_face;
            const bool known = id >= 0 && std::size_t(id) < d.materials.size();
            uses_default |= !known;
            mesh.add_face(&s.mesh.indices[corner], f.corners, f.line,
                          known ? std::uint32_t(id) : default_material);
            corner += std::size_t(f.corners);
        }
        d.meshes.push_back(mesh.finish(s.name));
    }
    if (d.meshes.empty()) throw Error(file + ": no faces (an OBJ mesh needs 'f' lines)");
    if (uses_default) {
        Material m;
        m.name = "default";
        d.materials.push_back(m);
    }

    d.stats.nodes = {{"v", int(lines.vertices.size())},
                     {"vn", int(lines.normals.size())},
                     {"vt", int(lines.texcoords.size())},
                     {"f", int(lines.faces.size())},
                     {"mtllib", mtl.files_read}};
    d.stats.degenerate_faces = lines.degenerate_faces;
    return d;
}

} // namespace pips::scene
