#include "scene/face_set.h"

#include <cmath>
#include <limits>
#include <unordered_map>

namespace pips::scene {

namespace {

constexpr std::uint32_t kUnmapped = std::numeric_limits<std::uint32_t>::max();
/// Normal generation compares every pair of triangles around a vertex; past this many the vertex
/// is shaded flat instead, so that a huge fan cannot make the read quadratic.
constexpr std::size_t kMaxSmoothedDegree = 1024;

std::string at(SourcePos p) {
    return std::to_string(p.line) + ":" + std::to_string(p.column);
}

std::string range_of(std::size_t n) {
    return n == 0 ? "none" : "0.." + std::to_string(n - 1);
}

/// An index list left at its default: Inventor's "use coordIndex" ([-1] or empty).
bool unset(const FieldValue& f) {
    return f.ints.empty() || (f.ints.size() == 1 && f.ints[0] == -1);
}

const char* binding_name(Binding b) {
    switch (b) {
    case Binding::default_binding:
        return "DEFAULT";
    case Binding::overall:
        return "OVERALL";
    case Binding::per_part:
        return "PER_PART";
    case Binding::per_part_indexed:
        return "PER_PART_INDEXED";
    case Binding::per_face:
        return "PER_FACE";
    case Binding::per_face_indexed:
        return "PER_FACE_INDEXED";
    case Binding::per_vertex:
        return "PER_VERTEX";
    case Binding::per_vertex_indexed:
        return "PER_VERTEX_INDEXED";
    }
    return "?";
}

/// Renumbers the source entries a mesh uses (coordinates, normals, texture coordinates) densely
/// in order of first use; dense table for lists that are small against their use, a hash map
/// for a huge shared list used a little (many small shapes over one Coordinate3).
class Compactor {
public:
    Compactor(std::size_t source_count, std::size_t references)
        : dense_(source_count <= 4 * references + 4096) {
        if (dense_) table_.assign(source_count, kUnmapped);
    }
    std::uint32_t operator()(std::uint32_t source) {
        if (dense_) {
            std::uint32_t& slot = table_[source];
            if (slot == kUnmapped) {
                slot = std::uint32_t(used_.size());
                used_.push_back(source);
            }
            return slot;
        }
        const auto [it, inserted] = map_.try_emplace(source, std::uint32_t(used_.size()));
        if (inserted) used_.push_back(source);
        return it->second;
    }
    /// Source index of each new index.
    const std::vector<std::uint32_t>& used() const { return used_; }

private:
    bool dense_;
    std::vector<std::uint32_t> table_;
    std::unordered_map<std::uint32_t, std::uint32_t> map_;
    std::vector<std::uint32_t> used_;
};

/// Per-corner normals averaged over the triangles around each vertex whose normals lie within
/// the crease angle of the corner's own triangle (area-weighted), as Inventor generates them.
void generate_normals(Mesh& m, float crease_angle) {
    const std::size_t nt = m.triangles.size();
    std::vector<Vec3> face(nt);
    std::vector<float> face_length(nt);
    for (std::size_t t = 0; t < nt; ++t) {
        const auto& tri = m.triangles[t];
        const Vec3 p0 = m.positions[tri[0]];
        face[t] = cross(m.positions[tri[1]] - p0, m.positions[tri[2]] - p0);
        face_length[t] = length(face[t]);
    }
    // Triangles around each vertex, in compressed rows.
    std::vector<std::uint32_t> offset(m.positions.size() + 1, 0);
    for (const auto& tri : m.triangles)
        for (std::uint32_t v : tri) ++offset[v + 1];
    for (std::size_t v = 0; v < m.positions.size(); ++v) offset[v + 1] += offset[v];
    std::vector<std::uint32_t> around(offset.back());
    std::vector<std::uint32_t> fill(offset.begin(), offset.end() - 1);
    for (std::size_t t = 0; t < nt; ++t)
        for (std::uint32_t v : m.triangles[t]) around[fill[v]++] = std::uint32_t(t);

    const float cos_crease = std::cos(std::fmin(crease_angle, 3.14159265f));
    m.normals.resize(3 * nt);
    m.normal_indices.resize(nt);
    for (std::size_t t = 0; t < nt; ++t) {
        const Vec3 own = face_length[t] > 0 ? face[t] / face_length[t] : Vec3{0, 0, 1};
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t v = m.triangles[t][k];
            Vec3 sum = own;
            const std::size_t degree = offset[v + 1] - offset[v];
            if (face_length[t] > 0 && degree <= kMaxSmoothedDegree) {
                sum = {0, 0, 0};
                for (std::uint32_t i = offset[v]; i < offset[v + 1]; ++i) {
                    const std::uint32_t o = around[i];
                    if (face_length[o] > 0 &&
                        dot(face[t], face[o]) >= cos_crease * face_length[t] * face_length[o])
                        sum += face[o];
                }
            }
            const float len = length(sum);
            m.normals[3 * t + k] = len > 0 && std::isfinite(len) ? sum / len : own;
            m.normal_indices[t][k] = std::uint32_t(3 * t + k);
        }
    }
}

} // namespace

std::size_t point_count(const IvNode* coordinates) {
    return coordinates ? coordinates->field("point").floats.size() / 3 : 0;
}

Polygons face_set_polygons(const FaceSetContext& ctx, bool with_slots) {
    const IvNode& n = *ctx.node;
    const std::size_t points = point_count(ctx.coordinates);
    auto source = [&] {
        return ctx.coordinates ? "the Coordinate3 at " + at(ctx.coordinates->pos) + " has " +
                                     std::to_string(points) + " points (" + range_of(points) + ")"
                               : std::string("no Coordinate3 is in effect");
    };
    Polygons poly;
    poly.first.push_back(0);
    if (n.kind() == NodeKind::indexed_face_set) {
        const FieldValue& ci = n.field("coordIndex");
        const SourcePos where = ci.given ? ci.pos : n.pos;
        poly.coord.reserve(ci.ints.size());
        if (with_slots) poly.slot.reserve(ci.ints.size());
        for (std::size_t k = 0; k < ci.ints.size(); ++k) {
            const std::int32_t v = ci.ints[k];
            if (v == -1) {
                poly.first.push_back(std::uint32_t(poly.coord.size()));
                continue;
            }
            if (v < 0 || std::size_t(v) >= points)
                fail_at(ctx.file, where,
                        "coordIndex[" + std::to_string(k) + "] = " + std::to_string(v) +
                            " is out of range: " + source() +
                            (v < 0 ? "; -1 is the only negative index (it ends a face)" : ""));
            poly.coord.push_back(std::uint32_t(v));
            if (with_slots) poly.slot.push_back(std::uint32_t(k));
        }
        if (poly.coord.size() > poly.first.back())
            poly.first.push_back(std::uint32_t(poly.coord.size()));
        return poly;
    }
    // FaceSet: numVertices consecutive coordinates per face from startIndex; a final -1 takes
    // the rest (SoFaceSet, SO_FACE_SET_USE_REST_OF_VERTICES).
    const FieldValue& start_field = n.field("startIndex");
    const FieldValue& counts = n.field("numVertices");
    const SourcePos where = counts.given ? counts.pos : n.pos;
    const std::int32_t start = start_field.ints[0];
    if (start < 0 || std::size_t(start) > points)
        fail_at(ctx.file, start_field.given ? start_field.pos : n.pos,
                "FaceSet startIndex " + std::to_string(start) + " is out of range: " + source());
    std::size_t next = std::size_t(start);
    for (std::size_t f = 0; f < counts.ints.size(); ++f) {
        std::int64_t c = counts.ints[f];
        if (c == -1) {
            if (f + 1 != counts.ints.size())
                fail_at(ctx.file, where,
                        "numVertices[" + std::to_string(f) +
                            "] = -1 (the rest of the coordinates) must be the last entry");
            c = std::int64_t(points - next);
        } else if (c < 0) {
            fail_at(ctx.file, where,
                    "numVertices[" + std::to_string(f) + "] = " + std::to_string(c) +
                        ": expected a vertex count, or -1 for the rest of the coordinates");
        }
        if (next + std::size_t(c) > points)
            fail_at(ctx.file, where,
                    "numVertices asks for coordinates up to " +
                        std::to_string(next + std::size_t(c) - 1) + " (face " + std::to_string(f) +
                        "), out of range: " + source());
        for (std::int64_t i = 0; i < c; ++i) {
            poly.coord.push_back(std::uint32_t(next + std::size_t(i)));
            if (with_slots) poly.slot.push_back(std::uint32_t(next + std::size_t(i)));
        }
        next += std::size_t(c);
        poly.first.push_back(std::uint32_t(poly.coord.size()));
    }
    return poly;
}

Mesh build_face_set(const FaceSetContext& ctx, FaceSetStats& stats) {
    const IvNode& n = *ctx.node;
    const bool indexed = n.kind() == NodeKind::indexed_face_set;
    const Binding mb = ctx.material_binding;
    Binding nb = ctx.normal_binding;
    if (nb == Binding::default_binding)
        nb = indexed ? Binding::per_vertex_indexed : Binding::per_vertex;
    const bool has_normals = ctx.normals && !ctx.normals->field("vector").floats.empty();
    const bool has_texcoords = ctx.texcoords && !ctx.texcoords->field("point").floats.empty();
    // Per-vertex index lists are read by each corner's place in coordIndex.
    const bool with_slots =
        indexed &&
        ((mb == Binding::per_vertex_indexed && !unset(n.field("materialIndex"))) ||
         (has_normals && nb == Binding::per_vertex_indexed && !unset(n.field("normalIndex"))) ||
         (has_texcoords && !unset(n.field("textureCoordIndex"))));
    const Polygons poly = face_set_polygons(ctx, with_slots);
    const std::size_t faces = poly.count();

    std::size_t triangle_total = 0;
    for (std::size_t p = 0; p < faces; ++p) {
        if (poly.size(p) >= 3)
            triangle_total += poly.size(p) - 2;
        else
            ++stats.degenerate_faces;
    }
    if (triangle_total > ctx.triangle_budget)
        fail_at(ctx.file, n.pos,
                "with the " + std::to_string(triangle_total) + " triangles of this " +
                    std::string(n.type_name()) + " the scene passes its limit of " +
                    std::to_string(ctx.triangle_limit) +
                    " triangles (is a big mesh USEd many times?)");

    auto index_field = [&](const char* name) -> const FieldValue* {
        return indexed ? &n.field(name) : nullptr;
    };
    const FieldValue* material_index = index_field("materialIndex");
    const FieldValue* normal_index = index_field("normalIndex");
    const FieldValue* texcoord_index = index_field("textureCoordIndex");
    auto field_pos = [&](const FieldValue* f) { return f && f->given ? f->pos : n.pos; };

    // An entry of an index list that must exist for the binding; `entry` counts faces or
    // coordIndex entries.
    auto list_entry = [&](const FieldValue& f, const char* name, std::size_t entry,
                          const char* per) -> std::int32_t {
        if (entry >= f.ints.size())
            fail_at(ctx.file, field_pos(&f),
                    std::string(name) + " has " + std::to_string(f.ints.size()) +
                        " entries; the binding needs one per " + per + " (entry " +
                        std::to_string(entry) + " is missing)");
        return f.ints[entry];
    };

    // ---- bindings: which value of a list a face (and its corner c) takes ----
    auto bound_index = [&](Binding b, const FieldValue* list, const char* list_name, std::size_t p,
                           std::uint32_t c) -> std::int32_t {
        switch (b) {
        case Binding::default_binding:
        case Binding::overall:
            return 0;
        case Binding::per_part:
        case Binding::per_face:
            return std::int32_t(p);
        case Binding::per_part_indexed:
        case Binding::per_face_indexed:
            if (!indexed) return std::int32_t(p);
            return list_entry(*list, list_name, p, "face");
        case Binding::per_vertex:
            return indexed ? std::int32_t(c) : std::int32_t(poly.coord[c]);
        case Binding::per_vertex_indexed:
            if (!indexed || unset(*list)) return std::int32_t(poly.coord[c]);
            return list_entry(*list, list_name, poly.slot[c], "coordIndex entry");
        }
        return 0;
    };
    // Materials: one per face; a per-vertex binding takes the face's first vertex's
    // (a simplification, docs/scene-format.md).
    auto material_of = [&](std::size_t p) {
        return bound_index(mb, material_index, "materialIndex", p, poly.first[p]);
    };

    // ---- normals: one source normal per corner ----
    const std::vector<float>* normal_values =
        ctx.normals ? &ctx.normals->field("vector").floats : nullptr;
    const std::size_t normal_count = normal_values ? normal_values->size() / 3 : 0;
    auto normal_of = [&](std::size_t p, std::uint32_t c) {
        return bound_index(nb, normal_index, "normalIndex", p, c);
    };

    // ---- texture coordinates: per vertex, indexed like coordinates unless listed ----
    const std::vector<float>* texcoord_values =
        ctx.texcoords ? &ctx.texcoords->field("point").floats : nullptr;
    const std::size_t texcoord_count = texcoord_values ? texcoord_values->size() / 2 : 0;
    auto texcoord_of = [&](std::uint32_t c) -> std::int32_t {
        if (!indexed || unset(*texcoord_index)) return std::int32_t(poly.coord[c]);
        return list_entry(*texcoord_index, "textureCoordIndex", poly.slot[c], "coordIndex entry");
    };

    auto out_of_range = [&](const char* what, std::int64_t value, const std::string& context,
                            const FieldValue* list, const std::string& have) {
        fail_at(ctx.file, field_pos(list),
                std::string(what) + " " + std::to_string(value) + " (" + context +
                    ") is out of range: " + have);
    };
    auto source_has = [&](const IvNode* source, std::size_t count, const char* type) {
        return source ? "the " + std::string(type) + " at " + at(source->pos) + " has " +
                            std::to_string(count) + " values (" + range_of(count) + ")"
                      : "no " + std::string(type) + " is in effect";
    };

    // An index out of range is reported at the list it came from, or at the node when it came
    // from counting faces or vertices.
    auto reads_list = [&](Binding b, const FieldValue* list) -> const FieldValue* {
        if (!indexed) return nullptr;
        if (b == Binding::per_part_indexed || b == Binding::per_face_indexed) return list;
        if (b == Binding::per_vertex_indexed && !unset(*list)) return list;
        return nullptr;
    };
    const FieldValue* material_list = reads_list(mb, material_index);
    const FieldValue* normal_list = reads_list(nb, normal_index);
    const FieldValue* texcoord_list = reads_list(Binding::per_vertex_indexed, texcoord_index);

    const bool reverse = ctx.ordering == VertexOrdering::clockwise;

    Mesh m;
    m.pos = n.pos;
    m.solid = ctx.shape_type == ShapeType::solid && ctx.ordering != VertexOrdering::unknown;
    m.triangles.reserve(triangle_total);
    m.triangle_materials.reserve(triangle_total);
    if (has_normals) m.normal_indices.reserve(triangle_total);
    if (has_texcoords) m.texcoord_indices.reserve(triangle_total);

    Compactor positions(point_count(ctx.coordinates), poly.coord.size());
    Compactor normals(normal_count, has_normals ? poly.coord.size() : 0);
    Compactor texcoords(texcoord_count, has_texcoords ? poly.coord.size() : 0);
    std::vector<std::uint32_t> corner_normal, corner_texcoord;
    std::vector<std::uint32_t> corner_position;

    for (std::size_t p = 0; p < faces; ++p) {
        const std::uint32_t size = poly.size(p);
        if (size < 3) continue;
        if (size > 3 && ctx.face_type == FaceType::unknown) stats.non_convex_risk = true;
        const std::int32_t mi = material_of(p);
        if (mi < 0 || mi >= ctx.material_period)
            out_of_range("material index", mi,
                         "face " + std::to_string(p) + ", MaterialBinding " + binding_name(mb),
                         material_list,
                         ctx.material_pos.line > 0
                             ? "the Material at " + at(ctx.material_pos) + " has " +
                                   std::to_string(ctx.material_period) + " values (" +
                                   range_of(std::size_t(ctx.material_period)) + ")"
                             : std::string("no Material is in effect, so the only index is 0"));
        const std::uint32_t material = ctx.material(mi);

        const std::uint32_t c0 = poly.first[p];
        corner_position.clear();
        corner_normal.clear();
        corner_texcoord.clear();
        for (std::uint32_t c = c0; c < c0 + size; ++c) {
            corner_position.push_back(positions(poly.coord[c]));
            if (has_normals) {
                const std::int32_t ni = normal_of(p, c);
                if (ni < 0 || std::size_t(ni) >= normal_count)
                    out_of_range("normal index", ni,
                                 "face " + std::to_string(p) + ", NormalBinding " +
                                     binding_name(nb),
                                 normal_list, source_has(ctx.normals, normal_count, "Normal"));
                corner_normal.push_back(normals(std::uint32_t(ni)));
            }
            if (has_texcoords) {
                const std::int32_t ti = texcoord_of(c);
                if (ti < 0 || std::size_t(ti) >= texcoord_count)
                    out_of_range("texture coordinate index", ti, "face " + std::to_string(p),
                                 texcoord_list,
                                 source_has(ctx.texcoords, texcoord_count, "TextureCoordinate2"));
                corner_texcoord.push_back(texcoords(std::uint32_t(ti)));
            }
        }
        // Fan from the first corner (convex polygons, as Inventor assumes by default).
        for (std::uint32_t i = 1; i + 1 < size; ++i) {
            std::uint32_t a = 0, b = i, c = i + 1;
            if (reverse) std::swap(b, c);
            m.triangles.push_back({corner_position[a], corner_position[b], corner_position[c]});
            if (has_normals)
                m.normal_indices.push_back({corner_normal[a], corner_normal[b], corner_normal[c]});
            if (has_texcoords)
                m.texcoord_indices.push_back(
                    {corner_texcoord[a], corner_texcoord[b], corner_texcoord[c]});
            m.triangle_materials.push_back(material);
        }
    }

    // ---- world-space values of what is used ----
    // Without a Coordinate3 every index was out of range, so nothing is used.
    static const std::vector<float> kNoPoints;
    const std::vector<float>& points =
        ctx.coordinates ? ctx.coordinates->field("point").floats : kNoPoints;
    m.positions.reserve(positions.used().size());
    for (std::uint32_t src : positions.used()) {
        const Vec3 p{points[3 * src], points[3 * src + 1], points[3 * src + 2]};
        const Vec3 w = ctx.object_to_world.point(p);
        if (!std::isfinite(w.x) || !std::isfinite(w.y) || !std::isfinite(w.z))
            fail_at(ctx.file, ctx.coordinates->pos,
                    "point " + std::to_string(src) +
                        " of this Coordinate3 overflows the float range in world space");
        m.positions.push_back(w);
    }
    if (has_normals) {
        const Affine inverse = ctx.object_to_world.inverse();
        m.normals.reserve(normals.used().size());
        for (std::uint32_t src : normals.used()) {
            const float* v = &(*normal_values)[3 * src];
            const Vec3 w = transform_normal<1>(inverse, Vec3{v[0], v[1], v[2]});
            const float len = length(w);
            if (!(len > 0) || !std::isfinite(len))
                fail_at(ctx.file, ctx.normals->pos,
                        "vector " + std::to_string(src) + " of this Normal is " +
                            (v[0] == 0 && v[1] == 0 && v[2] == 0 ? "zero"
                                                                 : "not finite in world space") +
                            ": a normal needs a direction");
            m.normals.push_back(w / len);
        }
    } else if (ctx.crease_angle > 0) {
        generate_normals(m, ctx.crease_angle);
    }
    if (has_texcoords) {
        m.texcoords.reserve(texcoords.used().size());
        for (std::uint32_t src : texcoords.used())
            m.texcoords.push_back(ctx.texture_matrix.apply(
                {(*texcoord_values)[2 * src], (*texcoord_values)[2 * src + 1]}));
    } else if (ctx.default_texcoords && !m.positions.empty()) {
        // Inventor's default mapping (SoIndexedFaceSet): s runs 0..1 along the longest side of
        // the object-space bounding box, t along the second longest, at the same scale.
        AABB box;
        for (std::uint32_t src : positions.used())
            box.extend(Vec3{points[3 * src], points[3 * src + 1], points[3 * src + 2]});
        const Vec3 d = box.diagonal();
        const int s_axis = d.x >= d.y ? (d.x >= d.z ? 0 : 2) : (d.y >= d.z ? 1 : 2);
        int t_axis = s_axis == 0 ? (d.y >= d.z ? 1 : 2)
                                 : (s_axis == 1 ? (d.x >= d.z ? 0 : 2) : (d.x >= d.y ? 0 : 1));
        const float extent = d[s_axis] > 0 ? d[s_axis] : 1.0f;
        m.texcoords.reserve(positions.used().size());
        for (std::uint32_t src : positions.used()) {
            const Vec3 p{points[3 * src], points[3 * src + 1], points[3 * src + 2]};
            m.texcoords.push_back(ctx.texture_matrix.apply(
                {(p[s_axis] - box.lo[s_axis]) / extent, (p[t_axis] - box.lo[t_axis]) / extent}));
        }
        m.texcoord_indices = m.triangles;
    }
    return m;
}

} // namespace pips::scene
