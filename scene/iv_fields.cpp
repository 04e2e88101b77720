#include "scene/iv_fields.h"

#include <vector>

namespace pips::scene {

namespace {

std::string enum_list(std::span<const EnumValue> enums) {
    std::string s;
    for (const EnumValue& e : enums) s += (s.empty() ? "" : ", ") + std::string(e.name);
    return s;
}

std::int32_t read_enum_name(IvLexer& lx, const Token& t, const FieldSpec& spec,
                            const std::string& where) {
    if (t.kind == TokenKind::atom)
        for (const EnumValue& e : spec.enums)
            if (e.name == t.text) return e.value;
    std::vector<std::string_view> names;
    for (const EnumValue& e : spec.enums) names.push_back(e.name);
    lx.fail(t.pos, "bad value " + IvLexer::describe(t) + " for " + where + ": expected one of " +
                       enum_list(spec.enums) +
                       (t.kind == TokenKind::atom ? did_you_mean(t.text, names) : ""));
}

/// Reads `width` numbers per value, bare (an SF field, or an MF field with one value) or as a
/// bracketed list of whole values (MF).
template <class T, class ReadNumber>
void read_numbers(IvLexer& lx, bool multi, int width, const std::string& where, std::vector<T>& out,
                  ReadNumber&& read_number) {
    if (!multi || lx.peek().kind != TokenKind::open_bracket) {
        for (int k = 0; k < width; ++k) read_number(lx.next());
        return;
    }
    const Token open = lx.next();
    // Every number takes at least two bytes with its separator: reserving that many (of which
    // only the pages written are ever touched) sizes a large list once instead of doubling it.
    out.reserve(out.size() + lx.bytes_until(']') / 2 + 1);
    const std::string unclosed = " (the '[' at " + std::to_string(open.pos.line) + ":" +
                                 std::to_string(open.pos.column) + " is not closed)";
    for (;;) {
        const Token first = lx.next();
        if (first.kind == TokenKind::close_bracket) return;
        if (first.kind != TokenKind::atom)
            lx.fail(first.pos, "expected a value or ']' in " + where + unclosed + ", found " +
                                   IvLexer::describe(first));
        read_number(first);
        for (int k = 1; k < width; ++k) {
            const Token t = lx.next();
            if (t.kind != TokenKind::atom)
                lx.fail(t.pos, "expected number " + std::to_string(k + 1) + " of " +
                                   std::to_string(width) + " of a value in " + where +
                                   (t.kind == TokenKind::end ? unclosed : "") + ", found " +
                                   IvLexer::describe(t));
            read_number(t);
        }
    }
}

} // namespace

int floats_per_value(FieldType t) {
    switch (t) {
    case FieldType::sf_float:
    case FieldType::mf_float:
        return 1;
    case FieldType::sf_vec2f:
    case FieldType::mf_vec2f:
        return 2;
    case FieldType::sf_vec3f:
    case FieldType::mf_vec3f:
    case FieldType::sf_color:
    case FieldType::mf_color:
        return 3;
    case FieldType::sf_rotation:
        return 4;
    case FieldType::sf_matrix:
        return 16;
    default:
        return 0;
    }
}

bool is_multi(FieldType t) {
    return t == FieldType::mf_int32 || t == FieldType::mf_float || t == FieldType::mf_vec2f ||
           t == FieldType::mf_vec3f || t == FieldType::mf_color;
}

FieldValue read_field_value(IvLexer& lx, const FieldSpec& spec, std::string_view owner) {
    FieldValue v;
    v.given = true;
    v.pos = lx.peek().pos;
    const std::string where = std::string(owner) + " " + std::string(spec.name);
    switch (spec.type) {
    case FieldType::sf_bool: {
        const Token t = lx.next();
        if (t.kind == TokenKind::atom && (t.text == "TRUE" || t.text == "1"))
            v.ints.push_back(1);
        else if (t.kind == TokenKind::atom && (t.text == "FALSE" || t.text == "0"))
            v.ints.push_back(0);
        else
            lx.fail(t.pos,
                    "expected TRUE or FALSE for " + where + ", found " + IvLexer::describe(t));
        break;
    }
    case FieldType::sf_int32:
    case FieldType::mf_int32: {
        const std::string what = "an integer of " + where;
        read_numbers(lx, spec.type == FieldType::mf_int32, 1, where, v.ints,
                     [&](const Token& t) { v.ints.push_back(lx.to_int32(t, what)); });
        break;
    }
    case FieldType::sf_enum: {
        const Token t = lx.next();
        v.ints.push_back(read_enum_name(lx, t, spec, where));
        break;
    }
    case FieldType::sf_bitmask: {
        std::int32_t mask = 0;
        const Token t = lx.next();
        if (t.kind == TokenKind::open_paren) {
            for (;;) {
                mask |= read_enum_name(lx, lx.next(), spec, where);
                const Token sep = lx.next();
                if (sep.kind == TokenKind::close_paren) break;
                if (sep.kind != TokenKind::bar)
                    lx.fail(sep.pos, "expected '|' or ')' in the bit mask of " + where +
                                         ", found " + IvLexer::describe(sep));
            }
        } else {
            mask = read_enum_name(lx, t, spec, where);
        }
        v.ints.push_back(mask);
        break;
    }
    case FieldType::sf_string: {
        const Token t = lx.next();
        if (t.kind == TokenKind::string)
            v.text = IvLexer::unquote(t);
        else if (t.kind == TokenKind::atom) // Inventor accepts a string without blanks unquoted
            v.text = std::string(t.text);
        else
            lx.fail(t.pos, "expected a string for " + where + ", found " + IvLexer::describe(t));
        break;
    }
    default: {
        const std::string what = "a number of " + where;
        read_numbers(lx, is_multi(spec.type), floats_per_value(spec.type), where, v.floats,
                     [&](const Token& t) { v.floats.push_back(lx.to_float(t, what)); });
        break;
    }
    }
    return v;
}

} // namespace pips::scene
