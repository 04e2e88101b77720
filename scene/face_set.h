#pragma once
// IndexedFaceSet and FaceSet to a world-space triangle Mesh: polygons from the index lists,
// material, normal and texture coordinate bindings, fan triangulation, normals generated with
// ShapeHints' creaseAngle, Inventor's default texture coordinates. Semantics follow the Open
// Inventor 2.1 reference pages of SoIndexedFaceSet, SoFaceSet, SoMaterialBinding and
// SoNormalBinding; simplifications are listed in docs/scene-format.md.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "scene/description.h"
#include "scene/iv_nodes.h"

namespace pips::scene {

/// What a face set takes from the traversal state.
struct FaceSetContext {
    std::string file;
    const IvNode* node = nullptr;        ///< the IndexedFaceSet or FaceSet
    const IvNode* coordinates = nullptr; ///< the Coordinate3 in effect, if any
    const IvNode* normals = nullptr;     ///< the Normal in effect, if any
    const IvNode* texcoords = nullptr;   ///< the TextureCoordinate2 in effect, if any
    Binding material_binding = Binding::default_binding;
    Binding normal_binding = Binding::default_binding;
    Affine object_to_world; ///< finite, non-singular (checked by the caller)
    TexTransform texture_matrix;
    bool default_texcoords = false; ///< make Inventor's default mapping when none are given
    VertexOrdering ordering = VertexOrdering::unknown;
    ShapeType shape_type = ShapeType::unknown;
    FaceType face_type = FaceType::convex;
    float crease_angle = 0;
    /// Values of the Material in effect (1 without one) and where it is, for range errors.
    int material_period = 1;
    SourcePos material_pos;
    std::size_t triangle_budget = 0; ///< what is left of ReadLimits::max_triangles
    std::size_t triangle_limit = 0;  ///< ReadLimits::max_triangles, for the message
    /// Description material of an Inventor material index (already checked against the period).
    std::function<std::uint32_t(std::int32_t)> material;
};

/// The polygons of a face set, every corner's coordinate index checked against the coordinates.
struct Polygons {
    std::vector<std::uint32_t> coord; ///< per corner: its coordinate index
    /// Per corner its entry in coordIndex; only when asked for (per-vertex index lists).
    std::vector<std::uint32_t> slot;
    std::vector<std::uint32_t> first; ///< per polygon its first corner, then the corner count
    std::size_t count() const { return first.empty() ? 0 : first.size() - 1; }
    std::uint32_t size(std::size_t p) const { return first[p + 1] - first[p]; }
};

Polygons face_set_polygons(const FaceSetContext& ctx, bool with_slots = false);

/// Number of points of a Coordinate3 (0 for none).
std::size_t point_count(const IvNode* coordinates);

struct FaceSetStats {
    int degenerate_faces = 0;
    bool non_convex_risk = false; ///< faceType UNKNOWN_FACE_TYPE and a polygon of 4+ corners
};

/// Builds the mesh. Throws pips::Error (at the node's field) for out-of-range indices, index
/// lists too short for their binding, zero normals and coordinates that overflow in world space.
Mesh build_face_set(const FaceSetContext& ctx, FaceSetStats& stats);

} // namespace pips::scene
