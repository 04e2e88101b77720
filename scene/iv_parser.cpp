#include "scene/iv_parser.h"

#include <unordered_map>

namespace pips::scene {

namespace {

std::string at(SourcePos p) {
    return std::to_string(p.line) + ":" + std::to_string(p.column);
}

/// Fields of Inventor nodes that the subset leaves out on purpose; a clearer message than
/// "unknown field".
std::string unsupported_field(std::string_view node, std::string_view field) {
    if (node == "Texture2" && field == "image")
        return "Texture2 field 'image' (an inline image) is not supported: give a filename";
    if ((node == "IndexedFaceSet" || node == "FaceSet") && field == "vertexProperty")
        return std::string(node) + " field 'vertexProperty' is not supported: put Coordinate3, "
                                   "Normal and TextureCoordinate2 nodes before the shape";
    return {};
}

std::string field_list(const NodeSpec& spec) {
    std::string s;
    for (const FieldSpec& f : spec.fields) s += (s.empty() ? "" : ", ") + std::string(f.name);
    return s.empty() ? "none" : s;
}

class Parser {
public:
    Parser(std::string_view text, const std::string& file, const ReadLimits& limits,
           const WarningSink& warn)
        : lx_(IvLexer::for_file(text, file)), limits_(limits), warn_(warn) {
        out_.file = file;
        out_.version = lx_.version();
    }

    IvFile run() {
        for (;;) {
            const Token& t = lx_.peek();
            if (t.kind == TokenKind::end) break;
            if (t.kind == TokenKind::close_brace)
                lx_.fail(t.pos, "unexpected '}': no node is open here");
            if (t.kind != TokenKind::atom)
                lx_.fail(t.pos, "expected a node (a type name such as Separator, or DEF or "
                                "USE), found " +
                                    IvLexer::describe(t));
            out_.roots.push_back(parse_node(1));
        }
        if (out_.roots.empty()) warn(lx_.peek().pos, "the file has no nodes: the scene is empty");
        return std::move(out_);
    }

private:
    void warn(const Warning& w) {
        ++out_.stats.warnings;
        if (warn_) warn_(w);
    }
    void warn(SourcePos pos, const std::string& message) { warn({out_.file, pos, message}); }

    std::string read_name(const char* after) {
        const Token t = lx_.next();
        if (t.kind != TokenKind::atom)
            lx_.fail(t.pos, std::string("expected a name after ") + after + ", found " +
                                IvLexer::describe(t));
        if (!is_valid_def_name(t.text))
            lx_.fail(t.pos, "bad name " + in_quotes(t.text) + " after " + after +
                                ": names are letters, digits and '_', not starting with a digit");
        return std::string(t.text);
    }

    const IvNode* parse_node(int depth) {
        Token t = lx_.next();
        if (depth > limits_.max_depth)
            lx_.fail(t.pos, "nodes are nested deeper than " + std::to_string(limits_.max_depth) +
                                " levels");
        if (t.text == "USE") {
            const SourcePos use_pos = lx_.peek().pos;
            const std::string name = read_name("USE");
            const auto it = defs_.find(name);
            if (it == defs_.end())
                lx_.fail(use_pos, "USE of undefined name " + in_quotes(name) +
                                      " (a DEF must come before its USE, outside the node it "
                                      "names)");
            ++out_.stats.uses;
            return it->second;
        }
        std::string def_name;
        SourcePos def_pos;
        const SourcePos node_pos = t.pos; // a node starts at its DEF, if it has one
        if (t.text == "DEF") {
            def_pos = lx_.peek().pos;
            def_name = read_name("DEF");
            t = lx_.next();
            if (t.text == "USE" || t.text == "DEF")
                lx_.fail(t.pos, "expected a node type after DEF " + def_name + ", found " +
                                    in_quotes(t.text));
        }
        if (t.kind != TokenKind::atom)
            lx_.fail(t.pos, "expected a node type, found " + IvLexer::describe(t));
        const NodeSpec* spec = find_node_spec(t.text);
        if (!spec)
            lx_.fail(t.pos, "unknown node type " + in_quotes(t.text) +
                                did_you_mean(t.text, node_type_names()) +
                                " (docs/scene-format.md lists the supported ones)");
        const Token open = lx_.next();
        if (open.kind != TokenKind::open_brace)
            lx_.fail(open.pos, "expected '{' after " + std::string(spec->name) + ", found " +
                                   IvLexer::describe(open));

        auto node = std::make_unique<IvNode>();
        node->spec = spec;
        node->pos = node_pos;
        node->def_name = def_name;
        node->fields = default_fields(*spec);
        const bool is_group = spec->role == NodeRole::group;
        for (;;) {
            const Token& tk = lx_.peek();
            if (tk.kind == TokenKind::close_brace) {
                lx_.next();
                break;
            }
            if (tk.kind == TokenKind::end)
                lx_.fail(tk.pos, "unexpected end of file: expected '}' to close the " +
                                     std::string(spec->name) + " at " + at(t.pos));
            if (tk.kind != TokenKind::atom)
                lx_.fail(tk.pos, "expected a field name" +
                                     std::string(is_group ? ", a child node" : "") + " or '}' in " +
                                     std::string(spec->name) + ", found " + IvLexer::describe(tk));
            std::size_t index = spec->fields.size();
            for (std::size_t i = 0; i < spec->fields.size(); ++i)
                if (spec->fields[i].name == tk.text) index = i;
            if (index < spec->fields.size()) {
                lx_.next();
                node->fields[index] = read_field_value(lx_, spec->fields[index], spec->name);
                continue;
            }
            if (const std::string u = unsupported_field(spec->name, tk.text); !u.empty())
                lx_.fail(tk.pos, u);
            const bool is_node =
                tk.text == "DEF" || tk.text == "USE" || find_node_spec(tk.text) != nullptr;
            if (is_group && is_node) {
                node->children.push_back(parse_node(depth + 1));
                continue;
            }
            std::vector<std::string_view> names;
            for (const FieldSpec& f : spec->fields) names.push_back(f.name);
            if (is_group) {
                for (std::string_view n : node_type_names()) names.push_back(n);
                lx_.fail(tk.pos, "unknown node or field " + in_quotes(tk.text) + " in " +
                                     std::string(spec->name) + did_you_mean(tk.text, names));
            }
            if (is_node)
                lx_.fail(tk.pos, std::string(spec->name) + " cannot have children: expected one " +
                                     "of its fields (" + field_list(*spec) + ") or '}', found " +
                                     in_quotes(tk.text) + " (is a '}' missing?)");
            lx_.fail(tk.pos, "unknown field " + in_quotes(tk.text) + " of " +
                                 std::string(spec->name) + did_you_mean(tk.text, names) +
                                 "; its fields are " + field_list(*spec));
        }

        if (!def_name.empty()) read_flags(*node, def_pos);
        ++out_.stats.nodes[std::string(spec->name)];
        const IvNode* done = node.get();
        out_.nodes.push_back(std::move(node));
        if (!def_name.empty()) defs_[def_name] = done;
        return done;
    }

    /// Name flags, with a warning for each that cannot mean anything on this kind of node.
    void read_flags(IvNode& node, SourcePos pos) {
        node.flags = parse_name_flags(node.def_name, [&](const std::string& m) { warn(pos, m); });
        for (const std::string& f : node.flags.found) ++out_.stats.flags[f];
        if (node.flags.empty()) return;
        const NodeRole role = node.spec->role;
        const std::string type(node.type_name());
        if (role == NodeRole::group || role == NodeRole::shape) return;
        if (role == NodeRole::texture) {
            // On a Texture2 the map words pick the slots the texture fills; nothing else applies.
            for (const std::string& f : node.flags.found) {
                bool is_map = false, is_mode = false;
                for (int s = 0; s < kMapSlots; ++s) {
                    is_map |= f == map_flag(MapSlot(s));
                    is_mode |= f == map_mode_flag(MapSlot(s));
                }
                if (is_map) continue;
                if (is_mode)
                    warn(pos, "the mode of flag '" + f + "' in DEF name " +
                                  in_quotes(node.def_name) +
                                  " has no effect on a Texture2: the texture fills the slot, and "
                                  "decal or modulate is the shape's flag");
                else
                    warn(pos, "flag '" + f + "' in DEF name " + in_quotes(node.def_name) +
                                  " has no effect on a Texture2 (there only the map flags count: "
                                  "they pick the slots the texture fills; put the rest on the "
                                  "shape)");
            }
            return;
        }
        warn(pos, "the name flags of DEF name " + in_quotes(node.def_name) +
                      " have no effect on a " + type +
                      " (put them on the shape or on its Separator)");
    }

    IvLexer lx_;
    const ReadLimits& limits_;
    const WarningSink& warn_;
    IvFile out_;
    std::unordered_map<std::string, const IvNode*> defs_;
};

} // namespace

bool is_valid_def_name(std::string_view name) {
    if (name.empty()) return false;
    auto letter = [](char c) {
        return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
    };
    if (!letter(name[0])) return false;
    for (char c : name)
        if (!letter(c) && !(c >= '0' && c <= '9')) return false;
    return true;
}

IvFile parse_iv(std::string_view text, const std::string& file, const ReadLimits& limits,
                const WarningSink& warn) {
    return Parser(text, file, limits, warn).run();
}

} // namespace pips::scene
