#include "scene/scene_files.h"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>

#include "core/error.h"
#include "scene/load.h"
#include "scene/obj_file.h"

namespace pips::scene {

SceneFiles read_scene_files(const std::filesystem::path& iv_path, const WarningSink& warn,
                            Description* scene) {
    if (is_obj_path(iv_path))
        throw Error("'" + iv_path.string() +
                    "' is an OBJ mesh: scenes are sent to the ranks as .iv files only");
    SceneFiles f;
    f.iv_path = iv_path.string();
    f.iv_text = read_file_bytes(iv_path);
    f.csg_path = std::filesystem::path(iv_path).replace_extension(".csg").string();
    std::error_code ec;
    if (std::filesystem::exists(f.csg_path, ec)) f.csg_text = read_file_bytes(f.csg_path);
    Description d = load_scene_text(f.iv_path, f.iv_text, f.csg_path, f.csg_text, warn);
    std::map<std::string, bool> seen;
    for (const Material& m : d.materials)
        for (const TextureMap& map : m.maps) {
            if (map.path.empty() || seen[map.path]) continue;
            seen[map.path] = true;
            try {
                f.textures.emplace_back(map.path, read_file_bytes(map.path));
            } catch (const Error&) {
                // compile_scene says what is missing, on rank 0, as without broadcasting.
            }
        }
    if (scene) *scene = std::move(d);
    return f;
}

namespace {

void put_string(std::string& out, const std::string& s) {
    const std::uint64_t n = s.size();
    out.append(reinterpret_cast<const char*>(&n), sizeof n);
    out += s;
}

class Unpacker {
public:
    explicit Unpacker(const std::string& bytes) : bytes_(bytes) {}
    std::string string() {
        std::uint64_t n = 0;
        take(&n, sizeof n);
        if (n > bytes_.size() - at_) bad();
        std::string s = bytes_.substr(at_, std::size_t(n));
        at_ += std::size_t(n);
        return s;
    }
    bool done() const { return at_ == bytes_.size(); }

private:
    void take(void* to, std::size_t n) {
        if (n > bytes_.size() - at_) bad();
        std::memcpy(to, bytes_.data() + at_, n);
        at_ += n;
    }
    [[noreturn]] static void bad() { throw Error("the broadcast scene is truncated"); }
    const std::string& bytes_;
    std::size_t at_ = 0;
};

} // namespace

std::string pack_scene_files(const SceneFiles& f) {
    std::string out;
    put_string(out, f.iv_path);
    put_string(out, f.iv_text);
    put_string(out, f.csg_path);
    put_string(out, f.csg_text ? "1" : "0");
    put_string(out, f.csg_text.value_or(""));
    put_string(out, std::to_string(f.textures.size()));
    for (const auto& [path, bytes] : f.textures) put_string(out, path), put_string(out, bytes);
    return out;
}

SceneFiles unpack_scene_files(const std::string& bytes) {
    Unpacker in(bytes);
    SceneFiles f;
    f.iv_path = in.string();
    f.iv_text = in.string();
    f.csg_path = in.string();
    const bool has_csg = in.string() == "1";
    std::string csg = in.string();
    if (has_csg) f.csg_text = std::move(csg);
    const std::size_t n = std::stoull(in.string());
    for (std::size_t i = 0; i < n; ++i) {
        std::string path = in.string();
        f.textures.emplace_back(std::move(path), in.string());
    }
    if (!in.done()) throw Error("the broadcast scene has trailing bytes");
    return f;
}

Description load_scene_files(const SceneFiles& f, const std::filesystem::path& texture_dir,
                             const WarningSink& warn) {
    Description d = load_scene_text(f.iv_path, f.iv_text, f.csg_path, f.csg_text, warn);
    std::map<std::string, std::string> local;
    for (std::size_t i = 0; i < f.textures.size(); ++i) {
        const auto& [path, bytes] = f.textures[i];
        // Numbered, so that two textures of one name in different folders stay apart; the
        // extension stays, since it says how to decode the file.
        const std::filesystem::path to =
            texture_dir /
            (std::to_string(i) + "_" + std::filesystem::path(path).filename().string());
        std::ofstream out(to, std::ios::binary);
        out.write(bytes.data(), std::streamsize(bytes.size()));
        if (!out.flush()) throw Error("cannot write '" + to.string() + "'");
        local[path] = to.string();
    }
    for (Material& m : d.materials)
        for (TextureMap& map : m.maps)
            if (const auto it = local.find(map.path); it != local.end()) map.path = it->second;
    return d;
}

} // namespace pips::scene
