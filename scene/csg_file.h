#pragma once
// The .csg file: named trees in prefix notation over the operators + (union), - (difference)
// and & (intersection), whose operands are the DEF names of useCSG objects of the scene or the
// names of other trees. Grammar and rules: docs/scene-format.md, "The .csg file".
//
//   card = & corner_useCSG round_useCSG      # one primitive: the rounded corner
//   die  = - cube_useCSG + pip1_useCSG pip2_useCSG

#include <string>
#include <string_view>
#include <vector>

#include "scene/description.h"
#include "scene/read_limits.h"

namespace pips::scene {

/// One node of a parsed expression: an operator or a name.
struct CsgExpr {
    CsgOp op = CsgOp::leaf;
    int left = -1, right = -1; ///< operator: operands, into CsgFile::nodes
    std::string name;          ///< leaf
    SourcePos pos;
};

struct CsgDefinition {
    std::string name;
    SourcePos pos;
    int root = -1; ///< into CsgFile::nodes
};

struct CsgFile {
    std::string file;
    std::vector<CsgExpr> nodes;
    std::vector<CsgDefinition> trees; ///< in file order
};

/// Parses the syntax only (no names are looked up). Throws pips::Error with line and column for
/// a missing tree name or '=', a missing operand, an unexpected character, a tree deeper than
/// limits.max_depth.
CsgFile parse_csg(std::string_view text, const std::string& file, const ReadLimits& limits = {});

/// Resolves the trees against the scene's useCSG objects and appends one CsgTree per tree that
/// no other tree uses, with the trees it uses inlined. Throws (at the .csg position, or the .iv
/// position of an object) for: an unknown name, a name that is not flagged useCSG, a name used
/// twice (by two trees or twice in one), a tree defined twice or named like an object, a
/// cycle of trees, a useCSG name shared by several shapes, and a useCSG object that no tree
/// uses. On error `scene` is unchanged.
void apply_csg(const CsgFile& csg, Description& scene, const ReadLimits& limits = {});

/// For a scene read without a .csg file: throws at the first useCSG object, saying which .csg
/// file was looked for.
void require_no_csg_operands(const Description& scene, const std::string& looked_for);

} // namespace pips::scene
