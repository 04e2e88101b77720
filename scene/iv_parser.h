#pragma once
// Open Inventor ASCII text to its node graph (IvFile): syntax, node types and field values, DEF
// and USE. What the nodes mean is scene/iv_convert.h's business.

#include <string>
#include <string_view>

#include "scene/diagnostics.h"
#include "scene/iv_nodes.h"
#include "scene/read_limits.h"

namespace pips::scene {

/// Parses a whole file. `file` names it in messages. Throws pips::Error at the first problem
/// (file:line:col and what was expected); warnings (name flags) go to `warn` as they are found.
///
/// A DEF name is bound when its node is complete, so a node cannot USE itself and the graph has
/// no cycles; a later DEF of the same name rebinds it for the USEs after it (as in Inventor).
IvFile parse_iv(std::string_view text, const std::string& file, const ReadLimits& limits = {},
                const WarningSink& warn = {});

/// Whether `name` is a valid DEF name here: a letter or '_', then letters, digits and '_'.
bool is_valid_def_name(std::string_view name);

} // namespace pips::scene
