#pragma once
// Field types and values of the Inventor subset, and reading one value from the token stream
// (Inventor 2.1 file format reference, "Fields": SF values are written bare, MF values bare for
// one value or in [ ] for any number, enums by name, bit masks as NAME or ( A | B )).

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "scene/iv_lexer.h"

namespace pips::scene {

enum class FieldType : std::uint8_t {
    sf_bool, ///< TRUE / FALSE (or 1 / 0)
    sf_int32,
    mf_int32,
    sf_float,
    mf_float,
    sf_vec2f,
    mf_vec2f,
    sf_vec3f,
    mf_vec3f,
    sf_color, ///< r g b
    mf_color,
    sf_rotation, ///< axis x y z, angle in radians
    sf_matrix,   ///< 16 numbers, row by row, for row vectors (v' = v M)
    sf_enum,
    sf_bitmask,
    sf_string,
};

struct EnumValue {
    std::string_view name;
    std::int32_t value;
};

struct FieldSpec {
    std::string_view name;
    FieldType type;
    /// The default as the file format reference writes it; read with the same code as the file.
    std::string_view default_text;
    std::span<const EnumValue> enums = {}; ///< sf_enum and sf_bitmask: the names allowed
};

/// One field's value. Float-based types keep their numbers flat (an MFVec3f of n values has
/// 3n floats); bools, integers, enums and bit masks keep theirs in `ints`; strings in `text`.
struct FieldValue {
    std::vector<float> floats;
    std::vector<std::int32_t> ints;
    std::string text;
    SourcePos pos;      ///< where the value was written; line 0 for a default
    bool given = false; ///< written in the file (not the default)
};

/// Floats per value of a float-based type (1 for SFFloat, 3 for SFVec3f, 16 for SFMatrix), or 0.
int floats_per_value(FieldType t);
/// Whether the type holds any number of values.
bool is_multi(FieldType t);

/// Reads one value of `spec` starting at the next token. `owner` is the node type, for messages
/// ("a number of IndexedFaceSet coordIndex").
FieldValue read_field_value(IvLexer& lexer, const FieldSpec& spec, std::string_view owner);

} // namespace pips::scene
