#include "scene/csg_file.h"

#include <map>

namespace pips::scene {

namespace {

std::string at(SourcePos p) {
    return std::to_string(p.line) + ":" + std::to_string(p.column);
}

enum class CsgToken : std::uint8_t { end, name, plus, minus, amp, equals };

struct Tok {
    CsgToken kind = CsgToken::end;
    std::string_view text;
    SourcePos pos;
};

char op_char(CsgOp op) {
    return op == CsgOp::unite ? '+' : op == CsgOp::subtract ? '-' : '&';
}

class CsgLexer {
public:
    CsgLexer(std::string_view text, const std::string& file) : text_(text), file_(file) {}

    Tok next() {
        if (peeked_) {
            peeked_ = false;
            return peek_;
        }
        return scan();
    }
    const Tok& peek() {
        if (!peeked_) {
            peek_ = scan();
            peeked_ = true;
        }
        return peek_;
    }
    [[noreturn]] void fail(SourcePos pos, const std::string& what) const {
        fail_at(file_, pos, what);
    }

private:
    Tok scan() {
        for (;;) {
            if (i_ == text_.size()) return {CsgToken::end, {}, pos()};
            const char c = text_[i_];
            if (c == '\n') {
                ++i_;
                ++line_;
                line_start_ = i_;
            } else if (c == ' ' || c == '\t' || c == '\r' || c == ',') {
                ++i_;
            } else if (c == '#') {
                while (i_ < text_.size() && text_[i_] != '\n') ++i_;
            } else {
                break;
            }
        }
        const SourcePos p = pos();
        const char c = text_[i_];
        auto one = [&](CsgToken k) {
            ++i_;
            return Tok{k, text_.substr(i_ - 1, 1), p};
        };
        switch (c) {
        case '+':
            return one(CsgToken::plus);
        case '-':
            return one(CsgToken::minus);
        case '&':
            return one(CsgToken::amp);
        case '=':
            return one(CsgToken::equals);
        default:
            break;
        }
        auto letter = [](char ch) {
            return (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || ch == '_';
        };
        auto digit = [](char ch) { return ch >= '0' && ch <= '9'; };
        if (letter(c)) {
            const std::size_t start = i_;
            while (i_ < text_.size() && (letter(text_[i_]) || digit(text_[i_]))) ++i_;
            return {CsgToken::name, text_.substr(start, i_ - start), p};
        }
        fail(p, "unexpected character " + in_quotes(text_.substr(i_, 1)) +
                    ": a .csg file has tree definitions 'NAME = EXPRESSION' with the operators "
                    "+ - & and DEF names");
    }
    SourcePos pos() const { return {line_, int(i_ - line_start_) + 1}; }

    std::string_view text_;
    const std::string& file_;
    std::size_t i_ = 0, line_start_ = 0;
    int line_ = 1;
    Tok peek_;
    bool peeked_ = false;
};

[[noreturn]] void fail_missing(const CsgLexer& lx, const CsgFile& out, int open_operator,
                               const CsgDefinition& tree, SourcePos pos, const std::string& found) {
    if (open_operator < 0)
        lx.fail(pos, "missing expression for tree '" + tree.name + "' (defined at " + at(tree.pos) +
                         "): found " + found);
    const CsgExpr& op = out.nodes[std::size_t(open_operator)];
    lx.fail(pos, std::string("missing operand: the '") + op_char(op.op) + "' at " + at(op.pos) +
                     " needs two, found " + found);
}

/// One expression in prefix notation, read with an explicit stack so that no input can
/// exhaust the call stack.
int parse_expression(CsgLexer& lx, CsgFile& out, const CsgDefinition& tree,
                     const ReadLimits& limits) {
    struct Open {
        int node;
        bool has_left;
    };
    std::vector<Open> open;
    for (;;) {
        const Tok t = lx.next();
        int value = -1;
        const int innermost = open.empty() ? -1 : open.back().node;
        switch (t.kind) {
        case CsgToken::plus:
        case CsgToken::minus:
        case CsgToken::amp: {
            if (int(open.size()) >= limits.max_depth)
                lx.fail(t.pos, "CSG tree '" + tree.name + "' is deeper than " +
                                   std::to_string(limits.max_depth) + " levels");
            CsgExpr e;
            e.op = t.kind == CsgToken::plus    ? CsgOp::unite
                   : t.kind == CsgToken::minus ? CsgOp::subtract
                                               : CsgOp::intersect;
            e.pos = t.pos;
            out.nodes.push_back(e);
            open.push_back({int(out.nodes.size()) - 1, false});
            continue;
        }
        case CsgToken::name:
            if (lx.peek().kind == CsgToken::equals)
                fail_missing(lx, out, innermost, tree, t.pos,
                             "the start of tree '" + std::string(t.text) + "'");
            out.nodes.push_back({CsgOp::leaf, -1, -1, std::string(t.text), t.pos});
            value = int(out.nodes.size()) - 1;
            break;
        case CsgToken::end:
            fail_missing(lx, out, innermost, tree, t.pos, "the end of the file");
        case CsgToken::equals:
            fail_missing(lx, out, innermost, tree, t.pos, "'='");
        }
        // A complete operand: fill the innermost open operator, closing those it completes.
        for (;;) {
            if (open.empty()) return value;
            Open& top = open.back();
            CsgExpr& op = out.nodes[std::size_t(top.node)];
            if (!top.has_left) {
                op.left = value;
                top.has_left = true;
                break;
            }
            op.right = value;
            value = top.node;
            open.pop_back();
        }
    }
}

struct Object {
    std::vector<ShapeRef> shapes;
    std::vector<SourcePos> positions;
};

} // namespace

CsgFile parse_csg(std::string_view text, const std::string& file, const ReadLimits& limits) {
    CsgFile out;
    out.file = file;
    CsgLexer lx(text, file);
    for (;;) {
        const Tok t = lx.next();
        if (t.kind == CsgToken::end) break;
        if (t.kind != CsgToken::name)
            lx.fail(t.pos, "missing tree name: expected 'NAME = EXPRESSION', found '" +
                               std::string(t.text) + "'");
        const Tok eq = lx.next();
        if (eq.kind != CsgToken::equals)
            lx.fail(eq.pos, "expected '=' after the tree name '" + std::string(t.text) +
                                "', found " +
                                (eq.kind == CsgToken::end ? std::string("the end of the file")
                                                          : in_quotes(eq.text)));
        CsgDefinition def{std::string(t.text), t.pos, -1};
        def.root = parse_expression(lx, out, def, limits);
        out.trees.push_back(std::move(def));
    }
    return out;
}

void apply_csg(const CsgFile& csg, Description& scene, const ReadLimits& limits) {
    const std::string& iv = scene.source;
    std::map<std::string, Object> objects;
    std::map<std::string, SourcePos> plain_shapes; // named shapes without useCSG, for hints
    auto collect = [&](const std::string& name, bool operand, ShapeRef ref, SourcePos pos) {
        if (name.empty()) return;
        if (!operand) {
            plain_shapes.emplace(name, pos);
            return;
        }
        objects[name].shapes.push_back(ref);
        objects[name].positions.push_back(pos);
    };
    for (std::size_t i = 0; i < scene.meshes.size(); ++i)
        collect(scene.meshes[i].name, scene.meshes[i].csg_operand,
                {ShapeRef::Kind::mesh, std::uint32_t(i)}, scene.meshes[i].pos);
    for (std::size_t i = 0; i < scene.shapes.size(); ++i)
        collect(scene.shapes[i].name, scene.shapes[i].csg_operand,
                {ShapeRef::Kind::shape, std::uint32_t(i)}, scene.shapes[i].pos);

    std::map<std::string, int> tree_of;
    for (std::size_t i = 0; i < csg.trees.size(); ++i) {
        const CsgDefinition& t = csg.trees[i];
        if (const auto it = tree_of.find(t.name); it != tree_of.end())
            fail_at(csg.file, t.pos,
                    "tree '" + t.name + "' is already defined at " +
                        at(csg.trees[std::size_t(it->second)].pos));
        if (objects.count(t.name))
            fail_at(csg.file, t.pos,
                    "tree name '" + t.name +
                        "' is also the DEF name of a "
                        "useCSG object in " +
                        iv + ": give the tree its own name");
        tree_of[t.name] = int(i);
    }

    // Every name is an operand once; what each tree uses of the other trees.
    std::map<std::string, SourcePos> used;
    std::vector<std::vector<std::pair<int, SourcePos>>> uses_trees(csg.trees.size());
    std::vector<bool> is_used_tree(csg.trees.size(), false);
    std::vector<std::string_view> known;
    for (const auto& [name, o] : objects) known.push_back(name);
    for (const auto& [name, t] : tree_of) known.push_back(name);
    for (std::size_t ti = 0; ti < csg.trees.size(); ++ti) {
        std::vector<int> stack{csg.trees[ti].root};
        while (!stack.empty()) {
            const CsgExpr& e = csg.nodes[std::size_t(stack.back())];
            stack.pop_back();
            if (e.op != CsgOp::leaf) {
                stack.push_back(e.right);
                stack.push_back(e.left);
                continue;
            }
            if (const auto u = used.find(e.name); u != used.end())
                fail_at(csg.file, e.pos,
                        "'" + e.name + "' is already an operand at " + at(u->second) +
                            ": each object or tree enters the CSG trees once");
            used.emplace(e.name, e.pos);
            if (const auto t = tree_of.find(e.name); t != tree_of.end()) {
                uses_trees[ti].push_back({t->second, e.pos});
                is_used_tree[std::size_t(t->second)] = true;
                continue;
            }
            const auto o = objects.find(e.name);
            if (o == objects.end()) {
                if (const auto p = plain_shapes.find(e.name); p != plain_shapes.end())
                    fail_at(csg.file, e.pos,
                            "'" + e.name + "' (" + iv + ":" + at(p->second) +
                                ") is not flagged useCSG: add _useCSG to its DEF name");
                fail_at(csg.file, e.pos,
                        "unknown name '" + e.name + "': neither a useCSG object of " + iv +
                            " nor a tree of this file" + did_you_mean(e.name, known));
            }
            if (o->second.shapes.size() > 1)
                fail_at(iv, o->second.positions[1],
                        "'" + e.name + "' names " + std::to_string(o->second.shapes.size()) +
                            " shapes (the first at " + at(o->second.positions[0]) +
                            "), but the CSG operand at " + csg.file + ":" + at(e.pos) +
                            " must be one shape: give each its own DEF name");
        }
    }

    // Cycles among trees: depth-first with colours, iteratively.
    std::vector<int> colour(csg.trees.size(), 0); // 0 new, 1 on the path, 2 done
    for (std::size_t start = 0; start < csg.trees.size(); ++start) {
        if (colour[start]) continue;
        std::vector<std::pair<int, std::size_t>> path{{int(start), 0}};
        colour[start] = 1;
        while (!path.empty()) {
            auto& [tree, next] = path.back();
            if (next == uses_trees[std::size_t(tree)].size()) {
                colour[std::size_t(tree)] = 2;
                path.pop_back();
                continue;
            }
            const auto [child, pos] = uses_trees[std::size_t(tree)][next++];
            if (colour[std::size_t(child)] == 1) {
                std::string cycle;
                bool on = false;
                for (const auto& [t, n] : path) {
                    on = on || t == child;
                    if (on) cycle += csg.trees[std::size_t(t)].name + " -> ";
                }
                fail_at(csg.file, pos,
                        "cycle in the CSG trees: " + cycle + csg.trees[std::size_t(child)].name);
            }
            if (colour[std::size_t(child)] == 0) {
                colour[std::size_t(child)] = 1;
                path.push_back({child, 0});
            }
        }
    }

    // Every useCSG object must be used.
    for (const auto& [name, o] : objects)
        if (!used.count(name))
            fail_at(iv, o.positions[0],
                    "'" + name + "' is flagged useCSG but no tree in " + csg.file + " uses it");

    // The trees no other tree uses are the primitives; inline what they name.
    std::vector<CsgTree> trees;
    for (std::size_t ti = 0; ti < csg.trees.size(); ++ti) {
        if (is_used_tree[ti]) continue;
        CsgTree tree;
        tree.name = csg.trees[ti].name;
        tree.pos = csg.trees[ti].pos;
        // (expression node, depth, parent slot to fill) in prefix order.
        struct Item {
            int expr;
            int depth;
            int parent;
            bool right;
        };
        std::vector<Item> stack{{csg.trees[ti].root, 1, -1, false}};
        while (!stack.empty()) {
            Item item = stack.back();
            stack.pop_back();
            const CsgExpr* e = &csg.nodes[std::size_t(item.expr)];
            // A name of a tree stands for its expression.
            while (e->op == CsgOp::leaf && tree_of.count(e->name))
                e = &csg.nodes[std::size_t(csg.trees[std::size_t(tree_of[e->name])].root)];
            if (item.depth > limits.max_depth)
                fail_at(csg.file, tree.pos,
                        "CSG tree '" + tree.name + "' is deeper than " +
                            std::to_string(limits.max_depth) +
                            " levels with the trees it uses inlined");
            const int index = int(tree.nodes.size());
            CsgNode node;
            node.op = e->op;
            if (e->op == CsgOp::leaf) node.operand = objects[e->name].shapes[0];
            tree.nodes.push_back(node);
            if (item.parent >= 0)
                (item.right ? tree.nodes[std::size_t(item.parent)].right
                            : tree.nodes[std::size_t(item.parent)].left) = index;
            if (e->op != CsgOp::leaf) {
                stack.push_back({e->right, item.depth + 1, index, true});
                stack.push_back({e->left, item.depth + 1, index, false});
            }
        }
        trees.push_back(std::move(tree));
    }
    scene.csg_source = csg.file;
    for (CsgTree& t : trees) scene.csg_trees.push_back(std::move(t));
}

void require_no_csg_operands(const Description& scene, const std::string& looked_for) {
    auto complain = [&](const std::string& name, SourcePos pos) {
        fail_at(scene.source, pos,
                "'" + name + "' is flagged useCSG but there is no .csg file (looked for " +
                    looked_for + ")");
    };
    for (const Mesh& m : scene.meshes)
        if (m.csg_operand) complain(m.name, m.pos);
    for (const Shape& s : scene.shapes)
        if (s.csg_operand) complain(s.name, s.pos);
}

} // namespace pips::scene
