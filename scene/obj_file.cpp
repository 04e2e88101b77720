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

/// Calls f(number, line) for each line of text as tinyobjloader splits them: at \n, \r\n or \r,
/// numbered from 1.
template <class F>
void for_each_line(std::string_view text, F&& f) {
    int number = 0;
    std::size_t at = 0;
    while (at < text.size()) {
        std::size_t end = text.find_first_of("\r\n", at);
        if (end == std::string_view::npos) end = text.size();
        const std::string_view line = text.substr(at, end - at);
        at =
            end < text.size() && text[end] == '\r' && end + 1 < text.size() && text[end + 1] == '\n'
                ? end + 2
                : end + 1;
        f(++number, line);
    }
}

/// A line's statement as tinyobjloader reads it: the text up to a NUL (it reads C strings),
/// without the blanks before it.
std::string_view statement(std::string_view line) {
    line = line.substr(0, line.find('\0'));
    const std::size_t first = line.find_first_not_of(" \t");
    return first == std::string_view::npos ? std::string_view() : line.substr(first);
}

bool is_blank(char c) {
    return c == ' ' || c == '\t';
}

/// Whether the statement starts with the keyword and a blank.
bool starts(std::string_view s, std::string_view keyword) {
    return s.size() > keyword.size() && s.substr(0, keyword.size()) == keyword &&
           is_blank(s[keyword.size()]);
}

/// What an index of a face corner refers to.
enum class IndexKind : std::uint8_t { vertex, texcoord, normal };

const char* name_of(IndexKind k) {
    static const char* names[] = {"vertex", "texture coordinate", "normal"};
    return names[int(k)];
}

/// "3 vertices", "1 normal", "no texture coordinates".
std::string counted(std::size_t n, IndexKind k) {
    static const char* plural[] = {"vertices", "texture coordinates", "normals"};
    return (n ? std::to_string(n) : std::string("no")) + " " +
           (n == 1 ? name_of(k) : plural[int(k)]);
}

/// The faces of an OBJ file, and where its statements are: tinyobjloader keeps no line numbers,
/// and it reads face indices with atoi, which wraps those beyond the int range
/// (99999999999999999999 reads as -1, the last vertex). So the faces are read here first, corner by
/// corner as tinyobjloader reads them, and every index is checked: a number other than 0, in the
/// int range, and naming a vertex (normal, texture coordinate) the file has.
class ObjScan {
public:
    struct Face {
        int line = 0;
        int corners = 0;
    };
    std::vector<Face> faces;    ///< faces of 3 or more corners, in file order
    std::vector<int> vertices;  ///< line of each 'v'
    std::vector<int> normals;   ///< of each 'vn'
    std::vector<int> texcoords; ///< of each 'vt'
    int degenerate_faces = 0;   ///< 'f' lines of fewer than 3 corners (tinyobjloader drops them)

    ObjScan(std::string_view text, const std::string& file) : file_(file) {
        for_each_line(text, [&](int number, std::string_view line) {
            const std::string_view s = statement(line);
            if (s.empty()) return;
            if (starts(s, "f")) {
                const int corners = face(number, line, s);
                if (corners >= 3)
                    faces.push_back({number, corners});
                else
                    ++degenerate_faces;
            } else if (starts(s, "v")) {
                vertices.push_back(number);
            } else if (starts(s, "vn")) {
                normals.push_back(number);
            } else if (starts(s, "vt")) {
                texcoords.push_back(number);
            }
        });
        // Positive indices count the whole file's vertices, written before the face or after it.
        for (const Index& f : forward_)
            if (std::uint64_t(f.value) > count(f.kind)) {
                const std::size_t n = count(f.kind);
                fail(f, "the file has " + counted(n, f.kind) +
                            (n ? " (1.." + std::to_string(n) + ")" : ""));
            }
    }

private:
    /// An index of a face corner: where it is, what it names, its value (saturated past the int
    /// range) and its text.
    struct Index {
        int line = 0, column = 0;
        IndexKind kind = IndexKind::vertex;
        std::int64_t value = 0;
        std::string corner, number;
    };

    std::size_t count(IndexKind k) const {
        return k == IndexKind::vertex   ? vertices.size()
               : k == IndexKind::normal ? normals.size()
                                        : texcoords.size();
    }

    [[noreturn]] void fail(const Index& f, const std::string& why) const {
        fail_at(file_, {f.line, f.column},
                "face corner " + in_quotes(f.corner) + ": " + name_of(f.kind) + " index " +
                    f.number + " is out of range: " + why);
    }

    /// The corners of a face statement s (within line, numbered `number`), read as
    /// tinyobjloader's parseTriple reads them: each index with atoi (blanks, a sign, digits),
    /// the next one after the next '/', ' ', '\t' or '\r'.
    int face(int number, std::string_view line, std::string_view s) {
        const std::size_t base = std::size_t(s.data() - line.data());
        std::size_t i = s.find_first_not_of(" \t", 1);
        int corners = 0;
        const auto skip = [&](std::size_t from) {
            const std::size_t e = s.find_first_of("/ \t\r", from);
            return e == std::string_view::npos ? s.size() : e;
        };
        while (i != std::string_view::npos && i < s.size()) {
            const std::size_t start = i;
            const std::size_t word_end = std::min(s.find_first_of(" \t", start), s.size());
            const auto index = [&](IndexKind kind) {
                check(number, int(base + start) + 1, s.substr(start, word_end - start), s, i, kind);
                i = skip(i);
            };
            index(IndexKind::vertex);
            if (i < s.size() && s[i] == '/') {
                ++i;
                if (i < s.size() && s[i] == '/') {
                    ++i;
                    index(IndexKind::normal);
                } else {
                    index(IndexKind::texcoord);
                    if (i < s.size() && s[i] == '/') {
                        ++i;
                        index(IndexKind::normal);
                    }
                }
            }
            ++corners;
            i = s.find_first_not_of(" \t\r", i);
        }
        return corners;
    }

    /// One index at s[i], read as atoi reads it, and checked.
    void check(int line, int column, std::string_view corner, std::string_view s, std::size_t i,
               IndexKind kind) {
        while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
        const std::size_t sign = i;
        const bool negative = i < s.size() && s[i] == '-';
        if (i < s.size() && (s[i] == '-' || s[i] == '+')) ++i;
        constexpr std::int64_t kBeyond = std::int64_t(1) << 40; // past any int, saturated there
        std::int64_t value = 0;
        for (; i < s.size() && s[i] >= '0' && s[i] <= '9'; ++i)
            value = std::min(kBeyond, value * 10 + (s[i] - '0'));
        if (value == 0)
            fail_at(file_, {line, column},
                    "face corner " + in_quotes(corner) + ": its " + name_of(kind) +
                        " index is 0 or not a number (OBJ counts from 1, and back from -1)");
        const std::size_t before = count(kind);
        if (std::uint64_t(value) <= before) return; // the usual case: nothing more to check
        Index f{line,
                column,
                kind,
                negative ? -value : value,
                std::string(corner),
                std::string(s.substr(sign, i - sign))};
        if (f.number.size() > 24) f.number = f.number.substr(0, 21) + "...";
        if (!negative) {
            forward_.push_back(std::move(f));
            return;
        }
        fail(f, counted(before, kind) + (before == 1 ? " is" : " are") +
                    " written before this face" +
                    (before ? " (-1..-" + std::to_string(before) + ")" : ""));
    }

    const std::string& file_;
    std::vector<Index> forward_; ///< positive indices beyond the count before their face
};

/// For each material an .mtl file defines, in the order tinyobjloader's LoadMtl stores them,
/// whether a Ka line sets its ambient colour (tinyobjloader leaves an unset one at 0 0 0).
/// LoadMtl stores a material at each newmtl after the first and at the end of the file.
std::vector<bool> ambient_written(std::string_view mtl) {
    std::vector<bool> blocks = {false};
    for_each_line(mtl, [&](int, std::string_view line) {
        // LoadMtl drops blanks at the end of the whole line before it reads it as a C string.
        const std::size_t last = line.find_last_not_of(" \t");
        const std::string_view s =
            statement(line.substr(0, last == std::string_view::npos ? 0 : last + 1));
        if (starts(s, "newmtl"))
            blocks.push_back(false);
        else if (starts(s, "Ka"))
            blocks.back() = true;
    });
    if (blocks.size() > 1) blocks.erase(blocks.begin());
    return blocks;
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
        const std::size_t before = materials->size();
        tinyobj::LoadMtl(names, materials, &in, warn, err);
        // Should our reading of the file ever disagree with LoadMtl's, every Ka counts as set.
        std::vector<bool> ka = ambient_written(bytes);
        const std::size_t added = materials->size() - before;
        if (ka.size() != added) ka.assign(added, true);
        ambient.resize(before, true);
        ambient.insert(ambient.end(), ka.begin(), ka.end());
        ++files_read;
        return true;
    }

    int files_read = 0;
    std::vector<bool> ambient; ///< per material read: whether its Ka was set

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
    else if (what.find("`l' line") != std::string::npos ||
             what.find("`p' line") != std::string::npos)
        what = "a line ('l') or point ('p') names a vertex 0 or not a number (OBJ counts vertices "
               "from 1)";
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

/// An .mtl material as ours: Ka (times kObjAmbientLight, where it is set), Kd, Ks, Ke, Ns
/// (0..1000, ours 0..1 of 128), d (opacity), Ni, the mirror weight Ks for the illumination models
/// with reflection (3 to 7), map_Ka, map_Kd and map_Ks modulating their colours, map_d as an
/// opacity map, map_bump with its -bm.
Material material(const tinyobj::material_t& m, bool ambient_set, const fs::path& folder,
                  const std::string& file) {
    Material out;
    out.name = m.name;
    if (ambient_set) out.ambient = colour(m.ambient) * kObjAmbientLight;
    out.diffuse = colour(m.diffuse);
    out.specular = colour(m.specular);
    out.emissive = colour(m.emission);
    for (const Vec3& c : {out.ambient, out.diffuse, out.specular, out.emissive})
        if (!finite(c) || c.x < 0 || c.y < 0 || c.z < 0)
            throw Error(file + ": material '" + m.name +
                        "' has a colour that is negative or not finite");
    if (!std::isfinite(m.shininess) || !std::isfinite(m.dissolve) || !std::isfinite(m.ior))
        throw Error(file + ": material '" + m.name + "' has an Ns, d or Ni that is not finite");
    out.shininess = std::clamp(m.shininess / 128.0f, 0.0f, 1.0f);
    out.transparency = std::clamp(1.0f - m.dissolve, 0.0f, 1.0f);
    if (m.ior > 0.0f) out.index_of_refraction = m.ior;
    if (m.illum >= 3 && m.illum <= 7) out.reflectivity = out.specular;
    out.maps[std::size_t(MapSlot::ambient)] =
        texture(m.ambient_texname, m.ambient_texopt, folder, MapMode::modulate);
    out.maps[std::size_t(MapSlot::diffuse)] =
        texture(m.diffuse_texname, m.diffuse_texopt, folder, MapMode::modulate);
    out.maps[std::size_t(MapSlot::transparency)] =
        texture(m.alpha_texname, m.alpha_texopt, folder, MapMode::opacity);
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
    return read_obj_contents(text, file, folder, warn, limits).scene;
}

ObjContents read_obj_contents(std::string_view text, const std::string& file,
                              const fs::path& folder, const WarningSink& warn,
                              const ReadLimits& limits) {
    const ObjScan lines(text, file);
    // Bounded before tinyobjloader stores anything: each face of n corners is n - 2 triangles.
    std::size_t triangles = 0;
    for (const ObjScan::Face& f : lines.faces) triangles += std::size_t(f.corners - 2);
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

    ObjContents contents;
    Description& d = contents.scene;
    d.source = file;
    for (std::size_t i = 0; i < materials.size(); ++i)
        d.materials.push_back(
            material(materials[i], i >= mtl.ambient.size() || mtl.ambient[i], folder, file));
    const std::uint32_t default_material = std::uint32_t(d.materials.size());
    bool uses_default = false;

    // The faces in file order, shape by shape: the scan's counts are the corners of each (the
    // loader's own per-face counts are bytes, which a face of 256 corners would wrap).
    std::size_t face = 0, total_corners = 0;
    for (const ObjScan::Face& f : lines.faces) total_corners += std::size_t(f.corners);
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
            const ObjScan::Face& f = lines.faces[face++];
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
        contents.default_material = default_material;
        d.materials.push_back(m);
    }

    d.stats.nodes = {{"v", int(lines.vertices.size())},
                     {"vn", int(lines.normals.size())},
                     {"vt", int(lines.texcoords.size())},
                     {"f", int(lines.faces.size())},
                     {"mtllib", mtl.files_read}};
    d.stats.degenerate_faces = lines.degenerate_faces;
    return contents;
}

} // namespace pips::scene
