#include "scene/cardgen.h"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "core/error.h"
#include "scene/iv_write.h"

namespace pips::scene {

namespace {

/// A value in [-1, 1] for vertex (i, j) and the seed: a 32-bit integer hash (the finaliser of
/// MurmurHash3 over the three words), so that the noise is the same on every machine.
float vertex_noise(int i, int j, std::uint32_t seed) {
    std::uint32_t h = seed * 0x9E3779B9u;
    for (std::uint32_t w : {std::uint32_t(i), std::uint32_t(j)}) {
        h ^= w + 0x7F4A7C15u + (h << 6) + (h >> 2);
        h ^= h >> 16;
        h *= 0x85EBCA6Bu;
        h ^= h >> 13;
        h *= 0xC2B2AE35u;
        h ^= h >> 16;
    }
    return float(h >> 8) * (2.0f / float(1u << 24)) - 1.0f;
}

bool plain_word(const std::string& s) {
    if (s.empty() || !std::isalpha(static_cast<unsigned char>(s[0]))) return false;
    for (char c : s)
        if (!std::isalnum(static_cast<unsigned char>(c))) return false;
    return true;
}

/// The flag words of a card material: its maps.
std::string map_words(const std::string& diffuse, const std::string& bump) {
    return std::string(diffuse.empty() ? "" : "_difftex") + (bump.empty() ? "" : "_bumpmap");
}

/// One side's meshes are built over the shared grid; vertices are numbered in order of first
/// use, as the .iv reader numbers them, so that written meshes read back identical.
class MeshBuilder {
public:
    MeshBuilder(std::string name, std::uint32_t material, std::size_t grid_vertices)
        : index_(grid_vertices, kUnused) {
        mesh_.name = std::move(name);
        material_ = material;
    }
    void triangle(const std::array<std::size_t, 3>& v, const std::vector<Vec3>& positions,
                  const std::vector<Vec3>& normals, const std::vector<Vec2>& uv) {
        std::array<std::uint32_t, 3> t{};
        for (int k = 0; k < 3; ++k) {
            std::uint32_t& id = index_[v[std::size_t(k)]];
            if (id == kUnused) {
                id = std::uint32_t(mesh_.positions.size());
                mesh_.positions.push_back(positions[v[std::size_t(k)]]);
                mesh_.normals.push_back(normals[v[std::size_t(k)]]);
                mesh_.texcoords.push_back(uv[v[std::size_t(k)]]);
            }
            t[std::size_t(k)] = id;
        }
        mesh_.triangles.push_back(t);
        mesh_.normal_indices.push_back(t);
        mesh_.texcoord_indices.push_back(t);
        mesh_.triangle_materials.push_back(material_);
    }
    Mesh take(bool csg_operand) {
        mesh_.csg_operand = csg_operand;
        return std::move(mesh_);
    }

private:
    static constexpr std::uint32_t kUnused = 0xFFFFFFFFu;
    Mesh mesh_;
    std::uint32_t material_ = 0;
    std::vector<std::uint32_t> index_;
};

Shape cutter(ShapeKind kind, const std::string& name, const Affine& placement, const Affine& local,
             std::uint32_t material) {
    Shape s;
    s.kind = kind;
    s.name = name;
    s.object_to_world = placement * local;
    s.part_materials.fill(material);
    s.csg_operand = true;
    return s;
}

} // namespace

float card_height(const CardOptions& o, float x, float y) {
    return o.warp * (0.25f * std::fabs(x - 0.5f) + 0.125f * std::fabs(x + y - 1.0f)) * o.width;
}

CardParts add_card(Description& d, const CardOptions& o) {
    if (o.strips_x < 1 || o.strips_y < 1)
        throw Error("card: strips must be 1 or more, found " + std::to_string(o.strips_x) + " x " +
                    std::to_string(o.strips_y));
    if (!(o.width > 0) || !(o.height > 0) || !std::isfinite(o.width) || !std::isfinite(o.height))
        throw Error("card: width and height must be greater than 0");
    if (!(o.thickness > 0)) throw Error("card: thickness must be greater than 0");
    if (!std::isfinite(o.warp) || !std::isfinite(o.noise))
        throw Error("card: warp and noise must be finite");
    if (!(o.corner_radius >= 0) || o.corner_radius > 0.5f * std::fmin(o.width, o.height))
        throw Error("card: corner radius must be 0 to half the card's width");
    if (!plain_word(o.name))
        throw Error("card: name '" + o.name + "' must be a letter then letters and digits");
    if (o.placement.determinant() == 0 || !std::isfinite(o.placement.determinant()))
        throw Error("card: the placement is singular");

    const int nx = o.strips_x, ny = o.strips_y;
    const float cw = o.width / float(nx), ch = o.height / float(ny);
    // Cells cut out at each corner: the fewest that cover the radius square.
    int cx = 0, cy = 0;
    if (o.corner_radius > 0) {
        cx = int(std::ceil(o.corner_radius / cw * (1.0f - 1e-6f)));
        cy = int(std::ceil(o.corner_radius / ch * (1.0f - 1e-6f)));
        cx = std::max(cx, 1), cy = std::max(cy, 1);
        if (2 * cx > nx || 2 * cy > ny)
            throw Error("card: corner radius " + std::to_string(o.corner_radius) +
                        " cm needs more cells than " + std::to_string(nx) + " x " +
                        std::to_string(ny) + " strips have");
    }

    // The grid in card space: back surface, face above it.
    const std::size_t stride = std::size_t(nx + 1);
    const std::size_t count = stride * std::size_t(ny + 1);
    auto vid = [&](int i, int j) { return std::size_t(j) * stride + std::size_t(i); };
    std::vector<Vec3> back_local(count);
    for (int j = 0; j <= ny; ++j)
        for (int i = 0; i <= nx; ++i) {
            const float x = float(i) / float(nx), y = float(j) / float(ny);
            float z = card_height(o, x, y);
            if (o.noise != 0) z += o.noise * vertex_noise(i, j, o.seed);
            back_local[vid(i, j)] = {x * o.width, y * o.height, z};
        }
    // Vertex normals (of the face, +z side): the average of the unit normals of the triangles
    // around each vertex, all of the grid (corners included, so the seams shade smoothly).
    auto cell_triangles = [&](int i, int j) {
        const std::size_t a = vid(i, j), b = vid(i + 1, j), c = vid(i + 1, j + 1),
                          e = vid(i, j + 1);
        return std::array<std::array<std::size_t, 3>, 2>{{{a, b, c}, {a, c, e}}};
    };
    std::vector<Vec3> normal_sum(count, Vec3{0, 0, 0});
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i)
            for (const auto& t : cell_triangles(i, j)) {
                const Vec3 n = normalize(cross(back_local[t[1]] - back_local[t[0]],
                                               back_local[t[2]] - back_local[t[0]]));
                for (std::size_t v : t) normal_sum[v] += n;
            }

    const Affine& place = o.placement;
    const Affine inverse = place.inverse();
    const bool mirrored = place.determinant() < 0;
    std::vector<Vec3> face_pos(count), back_pos(count), face_n(count), back_n(count);
    std::vector<Vec2> face_uv(count), back_uv(count);
    for (int j = 0; j <= ny; ++j)
        for (int i = 0; i <= nx; ++i) {
            const std::size_t v = vid(i, j);
            const Vec3 p = back_local[v];
            back_pos[v] = place.point(p);
            face_pos[v] = place.point({p.x, p.y, p.z + o.thickness});
            const Vec3 n = stable_unit(transform_normal<1>(inverse, normalize(normal_sum[v])));
            face_n[v] = n;
            back_n[v] = -n;
            const float s = float(i) / float(nx), t = float(j) / float(ny);
            face_uv[v] = {s, t};
            back_uv[v] = {1.0f - s, t}; // seen from below, the back image reads the right way
        }

    CardParts parts;
    parts.corner_cells_x = cx, parts.corner_cells_y = cy;
    const std::string face_flags = map_words(o.face_texture, o.bump_texture);
    const std::string back_flags = map_words(o.back_texture, "");
    auto material = [&](const std::string& name, const Vec3& colour, const std::string& diffuse,
                        const std::string& bump) {
        Material m;
        m.name = name;
        m.ambient = colour * 0.2f;
        m.diffuse = colour;
        m.specular = {0.2f, 0.2f, 0.2f};
        m.reflectivity = {0, 0, 0};
        m.shininess = 0.4f;
        m.maps[std::size_t(MapSlot::diffuse)].path = diffuse;
        m.maps[std::size_t(MapSlot::bump)].path = bump;
        d.materials.push_back(std::move(m));
        return std::uint32_t(d.materials.size() - 1);
    };
    // Reflectivity stays 0 (refl0): a card is glossy, not a mirror.
    parts.face_material = material(o.name + "Face" + face_flags + "_refl0", o.face_colour,
                                   o.face_texture, o.bump_texture);
    parts.back_material =
        material(o.name + "Back" + back_flags + "_refl0", o.back_colour, o.back_texture, "");

    auto in_corner = [&](int i, int j) -> int {
        if (cx == 0) return -1;
        const int qx = i < cx ? 0 : (i >= nx - cx ? 1 : -1);
        const int qy = j < cy ? 0 : (j >= ny - cy ? 1 : -1);
        return qx < 0 || qy < 0 ? -1 : qx + 2 * qy;
    };
    // Triangles of one side over the cells for which keep(i, j); the back is wound the other
    // way, so that its front faces down.
    auto side = [&](MeshBuilder& b, bool face, const auto& keep) {
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i) {
                if (!keep(i, j)) continue;
                for (auto t : cell_triangles(i, j)) {
                    if (face == mirrored) std::swap(t[1], t[2]);
                    if (face)
                        b.triangle(t, face_pos, face_n, face_uv);
                    else
                        b.triangle(t, back_pos, back_n, back_uv);
                }
            }
    };
    const auto main_cell = [&](int i, int j) { return in_corner(i, j) < 0; };
    MeshBuilder face_main(o.name + "Face" + face_flags + "_refl0", parts.face_material, count);
    MeshBuilder back_main(o.name + "Back" + back_flags + "_refl0", parts.back_material, count);
    side(face_main, true, main_cell);
    side(back_main, false, main_cell);
    parts.face_mesh = std::uint32_t(d.meshes.size());
    d.meshes.push_back(face_main.take(false));
    parts.back_mesh = std::uint32_t(d.meshes.size());
    d.meshes.push_back(back_main.take(false));
    parts.triangles =
        d.meshes[parts.face_mesh].triangles.size() + d.meshes[parts.back_mesh].triangles.size();
    if (cx == 0) return parts;

    // Each corner: its cells of both sides (open surfaces), ANDed with the volume whose
    // footprint is the cells' rectangle minus the part of the radius square outside the
    // quarter circle: a cylinder of the corner radius about the inner point, its axis along
    // card-space z, united with two boxes covering the rest of the rectangle (and a margin
    // past its inner edges, so that the seam with the main mesh is never clipped).
    Material cut;
    cut.name = o.name + "Cutter";
    d.materials.push_back(cut);
    const std::uint32_t cut_material = std::uint32_t(d.materials.size() - 1);
    const float r = o.corner_radius;
    const float rx = float(cx) * cw, ry = float(cy) * ch; // the cut rectangle
    const float margin = std::fmax(0.1f, r);
    for (int q = 0; q < 4; ++q) {
        const int qx = q & 1, qy = q >> 1;
        std::string tag = "_"; // (built in two steps: GCC 12 warns falsely on "_" + string)
        tag += std::to_string(q + 1);
        const auto corner_cell = [&](int i, int j) { return in_corner(i, j) == q; };
        MeshBuilder face(o.name + "FaceCorner" + tag + face_flags + "_refl0_useCSG",
                         parts.face_material, count);
        MeshBuilder back(o.name + "BackCorner" + tag + back_flags + "_refl0_useCSG",
                         parts.back_material, count);
        side(face, true, corner_cell);
        side(back, false, corner_cell);
        // The z range of the corner's cells, both sides.
        float zlo = INFINITY, zhi = -INFINITY;
        for (int j = 0; j <= ny; ++j)
            for (int i = 0; i <= nx; ++i) {
                const bool near_x = qx ? i >= nx - cx : i <= cx;
                const bool near_y = qy ? j >= ny - cy : j <= cy;
                if (!near_x || !near_y) continue;
                zlo = std::fmin(zlo, back_local[vid(i, j)].z);
                zhi = std::fmax(zhi, back_local[vid(i, j)].z + o.thickness);
            }
        zlo -= margin, zhi += margin;
        const float zmid = 0.5f * (zlo + zhi), zlen = zhi - zlo;
        // Corner point, and the direction into the card along x and y.
        const float x0 = qx ? o.width : 0.0f, y0 = qy ? o.height : 0.0f;
        const float sx = qx ? -1.0f : 1.0f, sy = qy ? -1.0f : 1.0f;
        const Vec3 inner{x0 + sx * r, y0 + sy * r, zmid};
        // Cylinder along its object y: turn y to card-space z.
        Affine turn{{1, 0, 0}, {0, 0, 1}, {0, -1, 0}, inner};
        Shape round = cutter(ShapeKind::cylinder, o.name + "CornerRound" + tag + "_useCSG", place,
                             turn, cut_material);
        round.radius = r;
        round.height = zlen;
        // Box A: from the inner point's x to past the rectangle's inner edge, the whole y range
        // of the rectangle and beyond the card's edge; box B the same with x and y swapped.
        auto box = [&](const std::string& which, float xa, float xb, float ya, float yb) {
            const float lo_x = std::fmin(xa, xb), hi_x = std::fmax(xa, xb);
            const float lo_y = std::fmin(ya, yb), hi_y = std::fmax(ya, yb);
            Shape s = cutter(ShapeKind::cube, o.name + "CornerBox" + which + tag + "_useCSG", place,
                             Affine::translate({0.5f * (lo_x + hi_x), 0.5f * (lo_y + hi_y), zmid}),
                             cut_material);
            s.size = {hi_x - lo_x, hi_y - lo_y, zlen};
            return s;
        };
        const Shape box_a = box("A", x0 + sx * r, x0 + sx * (rx + margin), y0 - sy * margin,
                                y0 + sy * (ry + margin));
        const Shape box_b = box("B", x0 - sx * margin, x0 + sx * (rx + margin), y0 + sy * r,
                                y0 + sy * (ry + margin));

        const auto face_index = std::uint32_t(d.meshes.size());
        Mesh face_mesh = face.take(true);
        parts.triangles += face_mesh.triangles.size();
        d.meshes.push_back(std::move(face_mesh));
        const auto back_index = std::uint32_t(d.meshes.size());
        Mesh back_mesh = back.take(true);
        parts.triangles += back_mesh.triangles.size();
        d.meshes.push_back(std::move(back_mesh));
        const auto shape0 = std::uint32_t(d.shapes.size());
        d.shapes.push_back(round);
        d.shapes.push_back(box_a);
        d.shapes.push_back(box_b);

        CsgTree tree;
        tree.name = o.name + "Corner" + tag;
        auto leaf = [](ShapeRef::Kind k, std::uint32_t i) {
            CsgNode n;
            n.operand = {k, i};
            return n;
        };
        auto op = [](CsgOp o_, int l, int r_) {
            CsgNode n;
            n.op = o_;
            n.left = l, n.right = r_;
            return n;
        };
        // & (+ face back) (+ round (+ boxA boxB)), in prefix order.
        tree.nodes = {op(CsgOp::intersect, 1, 4),
                      op(CsgOp::unite, 2, 3),
                      leaf(ShapeRef::Kind::mesh, face_index),
                      leaf(ShapeRef::Kind::mesh, back_index),
                      op(CsgOp::unite, 5, 6),
                      leaf(ShapeRef::Kind::shape, shape0),
                      op(CsgOp::unite, 7, 8),
                      leaf(ShapeRef::Kind::shape, shape0 + 1),
                      leaf(ShapeRef::Kind::shape, shape0 + 2)};
        parts.corner_trees.push_back(std::uint32_t(d.csg_trees.size()));
        d.csg_trees.push_back(std::move(tree));
    }
    return parts;
}

} // namespace pips::scene
