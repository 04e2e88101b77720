#include "scene/seed_scenes.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "scene/card_textures.h"
#include "scene/cardgen.h"
#include "scene/die.h"
#include "scene/iv_write.h"

namespace pips::scene {

namespace {

constexpr float kDegree = 0.0174532925f;
/// Gap left between a card or die and what it rests on (cm): a hair, so they never intersect.
constexpr float kClearance = 0.015f;
/// World units of bump for a machine-mark height of 1: emboss a few hundredths of a millimetre
/// deep, enough to catch a low light.
constexpr float kMarksScale = 0.003f;
/// The dice's red plastic: what it filters light by is this scaled to a red of 1.
const Vec3 kPlastic{0.8f, 0.16f, 0.12f};

/// A card already placed: enough to say how high its top is over a point of the table.
struct PlacedCard {
    CardOptions options;
    Affine to_card; ///< world to card space
    float base = 0; ///< world z of card space z = 0
    bool face_up = true;
};

/// A die already placed, as the square it covers and the height of its top.
struct PlacedDie {
    Affine to_die; ///< world to die space
    float half = 0.8f, top = 1.6f;
};

/// Builds a seed scene: a table, cards and dice resting on it and on each other, lights and a
/// camera.
class Composer {
public:
    Composer(const std::string& name, std::filesystem::path textures)
        : textures_(std::move(textures)) {
        d.source = name;
    }

    Description d;

    std::string texture(const std::string& file) const {
        return texture_file(textures_, file).string();
    }

    /// A square table of side 2 * half centred on (cx, cy), its texture repeating every `tile` cm.
    void table(const std::string& file, float half, float tile, const Vec3& colour, float cx = 0,
               float cy = 0) {
        Material m;
        m.name = "table_difftex";
        m.diffuse = colour;
        m.ambient = colour * 0.25f;
        m.reflectivity = m.specular;
        m.maps[std::size_t(MapSlot::diffuse)].path = texture(file);
        d.materials.push_back(m);
        Mesh t;
        t.name = "table_difftex";
        const float r = 2.0f * half / tile;
        t.positions = {{cx - half, cy - half, 0},
                       {cx + half, cy - half, 0},
                       {cx + half, cy + half, 0},
                       {cx - half, cy + half, 0}};
        t.texcoords = {{0, 0}, {r, 0}, {r, r}, {0, r}};
        t.triangles = {{0, 1, 2}, {0, 2, 3}};
        t.texcoord_indices = t.triangles;
        t.triangle_materials = {std::uint32_t(d.materials.size() - 1),
                                std::uint32_t(d.materials.size() - 1)};
        d.meshes.push_back(std::move(t));
    }

    /// The top of everything placed so far over the table point (x, y); 0 is the table.
    float height_at(float x, float y) const {
        float z = 0.0f;
        for (const PlacedCard& c : cards_) {
            const Vec3 p = c.to_card.point({x, y, 0});
            const CardOptions& o = c.options;
            if (p.x < 0 || p.y < 0 || p.x > o.width || p.y > o.height) continue;
            const float h = card_height(o, p.x / o.width, p.y / o.height);
            // Card space z: the back at h, the face thickness above; a face-down card is turned
            // over (z -> -z), so its top is the back.
            z = std::max(z, c.face_up ? c.base + h + o.thickness : c.base - h);
        }
        for (const PlacedDie& die : dice_) {
            const Vec3 p = die.to_die.point({x, y, 0});
            if (std::fabs(p.x) <= die.half && std::fabs(p.y) <= die.half) z = std::max(z, die.top);
        }
        return z;
    }

    /// A card of `code` (e.g. "AS"; empty: a plain white card) centred at (cx, cy), turned by
    /// `angle` degrees about z, face up or down, resting on what is under it.
    CardParts card(const std::string& code, float cx, float cy, float angle, bool face_up = true,
                   float warp = 0.25f, float noise = 0.0f, std::uint32_t seed = 0) {
        CardOptions o;
        o.name = "card" + std::to_string(cards_.size());
        o.warp = warp, o.noise = noise, o.seed = seed;
        if (!code.empty()) o.face_texture = texture(code + ".png");
        o.back_texture = texture("back.png");
        o.bump_texture = texture("marks.png");
        const Affine turn = Affine::rotate({0, 0, 1}, angle * kDegree);
        const Affine flip = face_up ? Affine::identity() : Affine::rotate({0, 1, 0}, 3.14159265f);
        const Affine local = turn * flip * Affine::translate({-o.width / 2, -o.height / 2, 0});
        // Lift it until every sampled point of its underside clears what is below.
        float base = 0.0f;
        const int n = 48;
        for (int j = 0; j <= n; ++j)
            for (int i = 0; i <= n; ++i) {
                const float x = float(i) / n, y = float(j) / n;
                const float h = card_height(o, x, y);
                const Vec3 w = local.point({x * o.width, y * o.height, 0});
                const float under = face_up ? h : -h - o.thickness;
                base = std::max(base, height_at(cx + w.x, cy + w.y) - under);
            }
        base += kClearance + o.noise;
        o.placement = Affine::translate({cx, cy, base}) * local;
        CardParts parts = add_card(d, o);
        // The printed side's ambient follows its texture too (modulated), so the shadows keep
        // the print.
        for (std::uint32_t m : {parts.face_material, parts.back_material}) {
            Material& mat = d.materials[m];
            mat.bump_scale = kMarksScale;
            mat.ambient = {0.22f, 0.22f, 0.22f};
            TextureMap& amb = mat.maps[std::size_t(MapSlot::ambient)];
            amb = mat.maps[std::size_t(MapSlot::diffuse)];
            if (!amb.path.empty()) amb.mode = MapMode::modulate;
        }
        cards_.push_back({o, o.placement.inverse(), base, face_up});
        return parts;
    }

    /// A die resting at (cx, cy) with `top` (1..6) up, turned by `angle` degrees about z.
    DieParts die(float cx, float cy, int top, float angle, float size = 1.6f) {
        DieOptions o;
        o.name = "die" + std::to_string(dice_.size());
        o.size = size;
        o.colour = kPlastic;
        const Affine up = to_top(top);
        const Affine turn = Affine::rotate({0, 0, 1}, angle * kDegree);
        float base = 0.0f;
        const int n = 8;
        for (int j = 0; j <= n; ++j)
            for (int i = 0; i <= n; ++i) {
                const Vec3 w =
                    turn.point({(float(i) / n - 0.5f) * size, (float(j) / n - 0.5f) * size, 0});
                base = std::max(base, height_at(cx + w.x, cy + w.y));
            }
        o.placement = Affine::translate({cx, cy, base + kClearance + size / 2}) * turn * up;
        DieParts parts = add_die(d, o);
        dice_.push_back({o.placement.inverse(), size / 2, base + kClearance + size});
        return parts;
    }

    /// A die balanced on one corner in the centre pip of the top face of die `below` (which must
    /// show 1, 3 or 5 on top), its body diagonal upright, turned by `angle` about it.
    void balanced_die(std::size_t below, float angle) {
        const PlacedDie& low = dice_[below];
        const Affine to_world = low.to_die.inverse();
        DieOptions o;
        o.name = "die" + std::to_string(dice_.size());
        o.colour = kPlastic;
        // The corner's rounding is a sphere of edge_radius r at (s/2 - r)(1, 1, 1) from the
        // centre. It rests on the rim of the pip (a spherical cap of radius pr, depth pd).
        const float r = o.edge_radius, s = o.size, pr = o.pip_radius, pd = o.pip_depth;
        const float rim = std::sqrt(pr * pr - (pr - pd) * (pr - pd));
        const float lift = std::sqrt(r * r - rim * rim); // corner sphere centre over the face
        const Vec3 pip = to_world.point({0, 0, 0}) + Vec3{0, 0, low.top - to_world.p.z};
        const float centre_up = lift + (s / 2 - r) * std::sqrt(3.0f);
        // Turn the die so that its corner (-1, -1, -1) points straight down.
        const Vec3 diag = normalize(Vec3{1, 1, 1});
        const Vec3 axis = normalize(cross(diag, Vec3{0, 0, 1}));
        const float tilt = std::acos(dot(diag, Vec3{0, 0, 1}));
        o.placement = Affine::translate(pip + Vec3{0, 0, centre_up}) *
                      Affine::rotate({0, 0, 1}, angle * kDegree) * Affine::rotate(axis, tilt);
        add_die(d, o);
        dice_.push_back({o.placement.inverse(), 0.0f, 0.0f});
    }

    /// The camera at `eye` looking at `at`, `fov` degrees high, 4:3.
    void camera(const Vec3& eye, const Vec3& at, float fov) {
        Camera c;
        c.position = eye;
        c.forward = stable_unit(at - eye);
        const Vec3 right = normalize(cross(c.forward, Vec3{0, 0, 1}));
        // One the reader keeps bit for bit, so the exported camera reads back the same.
        c.up = stable_up(c.forward, cross(right, c.forward));
        c.height_angle = fov * kDegree;
        c.aspect_ratio = 4.0f / 3.0f;
        c.near_distance = 0.1f;
        c.far_distance = 1000.0f;
        c.focal_distance = length(at - eye);
        d.camera = c;
    }

    void point_light(const Vec3& at, const Vec3& colour, float intensity) {
        Light l;
        l.kind = LightKind::point;
        l.name = "light" + std::to_string(d.lights.size());
        l.position = at, l.colour = colour, l.intensity = intensity;
        d.lights.push_back(l);
    }

    /// A square area light of side `side` centred at `centre`, facing toward `toward`.
    void area_light(const Vec3& centre, const Vec3& toward, float side, const Vec3& colour) {
        const Vec3 n = normalize(toward - centre);
        Vec3 u = cross(n, std::fabs(n.z) < 0.9f ? Vec3{0, 0, 1} : Vec3{1, 0, 0});
        u = normalize(u) * side;
        const Vec3 v = normalize(cross(n, u)) * side; // u x v points along n: the light's front
        Light l;
        l.kind = LightKind::area;
        l.name = "arealight" + std::to_string(d.lights.size());
        l.colour = colour, l.intensity = 1.0f;
        l.corner = centre - u * 0.5f - v * 0.5f;
        // Edges that survive the trip through the .iv file.
        l.edge_u = stable_edge(l.corner, u), l.edge_v = stable_edge(l.corner, v);
        d.lights.push_back(l);
    }

    /// An opaque matte quad (an occluder off camera, or a backdrop).
    void quad(const std::string& name, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& e,
              const Vec3& colour) {
        Material m;
        m.name = name;
        m.diffuse = colour;
        m.ambient = colour * 0.2f;
        m.reflectivity = m.specular;
        d.materials.push_back(m);
        Mesh q;
        q.name = name;
        q.positions = {a, b, c, e};
        q.triangles = {{0, 1, 2}, {0, 2, 3}};
        q.triangle_materials = {std::uint32_t(d.materials.size() - 1),
                                std::uint32_t(d.materials.size() - 1)};
        d.meshes.push_back(std::move(q));
    }

private:
    /// Die space to a frame where face `top` points up (+z).
    static Affine to_top(int top) {
        const Vec3 n = die_face_normal(top);
        if (n.z > 0.5f) return Affine::identity();
        if (n.z < -0.5f) return Affine::rotate({1, 0, 0}, 3.14159265f);
        const Vec3 axis = normalize(cross(n, Vec3{0, 0, 1}));
        return Affine::rotate(axis, 3.14159265f / 2);
    }

    std::filesystem::path textures_;
    std::vector<PlacedCard> cards_;
    std::vector<PlacedDie> dice_;
};

const Vec3 kWhite{1, 1, 1};
const Vec3 kWarm{1.0f, 0.95f, 0.85f};
const Vec3 kCool{0.75f, 0.82f, 1.0f};

Description dieclose(const std::filesystem::path& tex, bool small) {
    Composer c(small ? "diegood" : "dieclose", tex);
    c.table("felt.png", 40, 12, {0.1f, 0.4f, 0.2f});
    c.die(0, 0, 5, 30);
    c.area_light({-6, -4, 12}, {0, 0, 0}, 4, kWarm * 0.9f);
    c.point_light({8, -10, 6}, kCool, 0.35f);
    if (small)
        c.camera({4.5f, -7.5f, 6.0f}, {0, 0, 0.6f}, 30);
    else
        c.camera({2.6f, -4.2f, 3.6f}, {0, 0, 0.7f}, 30);
    return c.d;
}

Description backlit_die(const std::filesystem::path& tex) {
    Composer c("backlit-die", tex);
    c.table("felt.png", 40, 12, {0.25f, 0.25f, 0.25f});
    c.die(0, 0, 1, 0);
    // A small bright light straight behind the die, facing the camera, in the dark; a faint
    // fill from the front.
    c.area_light({0, 5, 0.8f}, {0, -5, 0.8f}, 1.0f, kWhite * 2.5f);
    c.point_light({-3, -8, 5}, kWhite, 0.05f);
    c.camera({0, -6.5f, 0.9f}, {0, 0, 0.8f}, 26);
    return c.d;
}

Description bigdiecards(const std::filesystem::path& tex) {
    Composer c("bigdiecards", tex);
    c.table("wood.png", 40, 20, {0.6f, 0.4f, 0.25f});
    c.card("QH", -1.5f, 5.0f, 12);
    c.card("9S", 2.5f, 5.5f, -18);
    c.die(0, 0, 2, 35);
    c.area_light({-5, -6, 12}, {0, 2, 0}, 4, kWarm);
    c.point_light({6, -6, 8}, kCool, 0.3f);
    c.camera({0.4f, -5.4f, 2.7f}, {0.1f, 1.2f, 0.6f}, 32);
    return c.d;
}

Description houseofcards(const std::filesystem::path& tex) {
    Composer c("houseofcards", tex);
    c.table("wood.png", 60, 20, {0.6f, 0.4f, 0.25f});
    const struct {
        const char* code;
        float x, y, angle;
        bool up;
    } pile[] = {{"", -0.8f, 0.4f, 8, false},    {"3C", 1.0f, -0.5f, -25, true},
                {"8D", -1.5f, -1.2f, 40, true}, {"JS", 0.6f, 1.3f, -5, true},
                {"", 1.8f, 0.2f, 70, false},    {"KH", -0.4f, -0.3f, 18, true},
                {"AS", 0.3f, 0.2f, -12, true}};
    for (const auto& p : pile) c.card(p.code, p.x, p.y, p.angle, p.up, 0.12f);
    // A low warm key light raking across the pile (the machine marks catch it), a soft area
    // light above, and two boards off camera that cut the key light into shadow bands.
    c.point_light({-40, 6, 5}, kWarm, 0.55f);
    c.area_light({6, -8, 22}, {0, 0, 0}, 6, kWhite * 0.55f);
    c.quad("board0", {-28, 0, 0}, {-28, 2.5f, 0}, {-28, 2.5f, 8}, {-28, 0, 8}, {0.3f, 0.3f, 0.3f});
    c.quad("board1", {-25, 5, 0}, {-25, 7.5f, 0}, {-25, 7.5f, 8}, {-25, 5, 8}, {0.3f, 0.3f, 0.3f});
    c.camera({7, -16.5f, 13}, {0, 0.2f, 0.2f}, 30);
    return c.d;
}

Description jack_die(const std::filesystem::path& tex) {
    Composer c("jack-die", tex);
    c.table("felt.png", 60, 12, {0.1f, 0.4f, 0.2f});
    const char* hand[] = {"10S", "JS", "QS", "KS", "AS"};
    for (int i = 0; i < 5; ++i) {
        const float a = float(i - 2) * 14.0f;
        const float x = float(i - 2) * 2.2f, y = -0.12f * float((i - 2) * (i - 2));
        c.card(hand[i], x, y, -a, true, 0.2f);
    }
    c.die(7.5f, -3.0f, 3, -20);
    c.area_light({-8, -10, 20}, {0, 0, 0}, 6, kWarm);
    c.point_light({14, -6, 9}, kCool, 0.3f);
    c.camera({3, -23, 18}, {1.5f, -1.0f, 0}, 34);
    return c.d;
}

Description spread(const std::filesystem::path& tex) {
    Composer c("spread", tex);
    c.table("felt.png", 60, 12, {0.1f, 0.4f, 0.2f});
    // Nine cards on a half circle opening toward the camera, each pointing at the centre.
    const char* cards[] = {"2H", "5C", "7D", "9S", "JH", "QC", "KD"};
    for (int i = 0; i < 7; ++i) {
        const float a = (180.0f / 6.0f) * float(i) * kDegree; // 0 .. 180 degrees
        const float r = 9.0f;
        c.card(cards[i], r * std::cos(a), r * std::sin(a) - 2.0f, (a / kDegree) - 90.0f, true,
               0.2f);
    }
    // In the middle, a face-down card with two dice: the upper balanced on a corner in the
    // centre pip of the lower's 5.
    c.card("", 0, 0.5f, 10, false, 0.15f);
    c.die(0.2f, 0.6f, 5, 25);
    c.balanced_die(0, 40);
    c.area_light({-7, -9, 22}, {0, 0, 0}, 6, kWarm);
    c.point_light({12, -8, 10}, kCool, 0.3f);
    c.camera({0, -24, 25}, {0, 3.0f, 0}, 40);
    return c.d;
}

Description twocards(const std::filesystem::path& tex) {
    Composer c("twocards", tex);
    c.table("wood.png", 40, 20, {0.6f, 0.4f, 0.25f});
    c.card("8S", -1.0f, 0.3f, 14, true, 0.22f);
    c.card("QD", 1.2f, -0.4f, -16, true, 0.22f);
    // A light where the cards mirror it toward the camera: a broad highlight on the glossy
    // stock, broken up by the machine marks; a soft fill from the front.
    c.point_light({-1.4f, 20, 14.5f}, kWarm, 0.6f);
    c.area_light({-6, -8, 18}, {0, 0, 0}, 5, kWhite * 0.35f);
    c.camera({1, -14, 10}, {0, 0.2f, 0}, 32);
    return c.d;
}

} // namespace

const std::vector<std::string>& seed_scene_names() {
    static const std::vector<std::string> names = {"backlit-die", "bigdiecards",  "dieclose",
                                                   "diegood",     "houseofcards", "jack-die",
                                                   "spread",      "twocards"};
    return names;
}

std::string seed_scene_summary(const std::string& name) {
    if (name == "backlit-die") return "the die lit from behind: bright lines inside its dark edges";
    if (name == "bigdiecards") return "a close-up of the die with two cards seen through it";
    if (name == "dieclose") return "the die alone, close: CSG pips, rounded edges and corners";
    if (name == "diegood") return "a smaller view of dieclose";
    if (name == "houseofcards") return "seven cards piled up under raking light and shadows";
    if (name == "jack-die") return "a royal flush in spades and a die";
    if (name == "spread") return "cards in a half circle, two dice balanced on a face-down card";
    if (name == "twocards") return "two cards, machine marks and highlights in a low light";
    return {};
}

Description seed_scene(const std::string& name, const std::filesystem::path& tex) {
    if (name == "backlit-die") return backlit_die(tex);
    if (name == "bigdiecards") return bigdiecards(tex);
    if (name == "dieclose") return dieclose(tex, false);
    if (name == "diegood") return dieclose(tex, true);
    if (name == "houseofcards") return houseofcards(tex);
    if (name == "jack-die") return jack_die(tex);
    if (name == "spread") return spread(tex);
    if (name == "twocards") return twocards(tex);
    throw Error("unknown seed scene '" + name + "'");
}

Description bendcard_frame(int frame, int frames, const std::filesystem::path& tex) {
    if (frames < 1 || frame < 0 || frame >= frames)
        throw Error("bendcard: frame " + std::to_string(frame) + " of " + std::to_string(frames));
    Composer c("bendcard", tex);
    c.table("felt.png", 40, 12, {0.1f, 0.4f, 0.2f});
    const float f = frames > 1 ? float(frame) / float(frames - 1) : 0.0f;
    // From flat to bent well beyond a played card, and ever more battered.
    c.card("JH", 0, 0, 20, true, 1.6f * f, 0.04f * f * f, 7);
    c.area_light({-6, -8, 16}, {0, 0, 0}, 5, kWarm);
    c.point_light({10, -4, 6}, kCool, 0.35f);
    c.camera({3, -12, 9}, {0, 0, 0.8f}, 38);
    return c.d;
}

} // namespace pips::scene
