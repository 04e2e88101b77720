#include "scene/iv_lexer.h"

#include <cfloat>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>

namespace pips::scene {

namespace {

// Character classes of the Inventor ASCII format, one table lookup per byte.
enum : std::uint8_t {
    kOther = 0,
    kSpace = 1,
    kNewline = 2,
    kPunct = 3,
    kComment = 4,
    kQuote = 5,
    kAtom = 6
};

struct CharTable {
    std::uint8_t cls[256];
    constexpr CharTable() : cls{} {
        for (int c = 0x21; c < 0x7f; ++c) cls[c] = kAtom;
        cls[int(' ')] = cls[int('\t')] = cls[int('\r')] = cls[int('\f')] = cls[int('\v')] = kSpace;
        cls[int(',')] = kSpace;
        cls[int('\n')] = kNewline;
        for (char c : {'{', '}', '[', ']', '(', ')', '|'}) cls[int(c)] = kPunct;
        cls[int('#')] = kComment;
        cls[int('"')] = kQuote;
    }
};
constexpr CharTable kChars;

std::uint8_t char_class(char c) {
    return kChars.cls[static_cast<unsigned char>(c)];
}

std::string hex_byte(unsigned char c) {
    static const char* hex = "0123456789abcdef";
    return std::string("0x") + hex[c >> 4] + hex[c & 15];
}

bool is_number_char(char c) {
    return (c >= '0' && c <= '9') || c == '.' || c == 'e' || c == 'E' || c == '+' || c == '-';
}

} // namespace

IvLexer IvLexer::for_fragment(std::string_view text, std::string name) {
    IvLexer lx(text, std::move(name));
    lx.cursor_ = lx.line_start_ = text.data();
    return lx;
}

IvLexer IvLexer::for_file(std::string_view text, std::string file) {
    IvLexer lx(text, std::move(file));
    const SourcePos start{1, 1};
    if (text.empty())
        lx.fail(start, "empty file: expected the header '#Inventor V2.1 ascii' on line 1");
    const std::size_t eol = text.find('\n');
    std::string_view header = text.substr(0, eol);
    while (!header.empty() &&
           (header.back() == '\r' || header.back() == ' ' || header.back() == '\t'))
        header.remove_suffix(1);
    constexpr std::string_view kPrefix = "#Inventor ";
    if (header.substr(0, kPrefix.size()) != kPrefix) {
        const std::string_view head = text.substr(0, 1024);
        if (head.find('\0') != std::string_view::npos)
            lx.fail(start, "a binary file, not an Open Inventor ASCII scene (expected the header "
                           "'#Inventor V2.1 ascii')");
        lx.fail(start, "not an Open Inventor file: expected the header '#Inventor V2.1 ascii' on "
                       "line 1, found " +
                           in_quotes(header));
    }
    const std::string_view rest = header.substr(kPrefix.size());
    const std::size_t space = rest.find(' ');
    const std::string_view version = rest.substr(0, space);
    std::string_view format =
        space == std::string_view::npos ? std::string_view() : rest.substr(space + 1);
    while (!format.empty() && (format.front() == ' ' || format.front() == '\t'))
        format.remove_prefix(1);
    if (format == "binary")
        lx.fail(start, "binary Open Inventor file: pips reads the ASCII format only (convert it "
                       "with 'ivcat', which writes ASCII)");
    if (version != "V2.1" && version != "V2.0" && version != "V1.0")
        lx.fail(start, "unsupported Inventor version " + in_quotes(version) +
                           ": expected '#Inventor V2.1 ascii' (or V2.0, V1.0)");
    if (format != "ascii")
        lx.fail(start,
                "expected 'ascii' after the version in the header, found " + in_quotes(format));
    lx.version_ = std::string(version);
    if (eol == std::string_view::npos) {
        lx.cursor_ = text.data() + text.size();
        lx.line_start_ = text.data();
    } else {
        lx.cursor_ = lx.line_start_ = text.data() + eol + 1;
        lx.line_ = 2;
    }
    return lx;
}

Token IvLexer::scan() {
    const char* const end = text_.data() + text_.size();
    const char* p = cursor_;
    // Whitespace and comments.
    for (;;) {
        if (p == end) {
            cursor_ = p;
            return {TokenKind::end, {}, pos_of(p)};
        }
        const std::uint8_t cls = char_class(*p);
        if (cls == kSpace) {
            ++p;
        } else if (cls == kNewline) {
            ++p;
            ++line_;
            line_start_ = p;
        } else if (cls == kComment) {
            while (p != end && *p != '\n') ++p;
        } else {
            break;
        }
    }
    const char* const start = p;
    const SourcePos pos = pos_of(p);
    const std::uint8_t cls = char_class(*p);
    if (cls == kAtom) {
        while (p != end && char_class(*p) == kAtom) ++p;
        cursor_ = p;
        return {TokenKind::atom, std::string_view(start, std::size_t(p - start)), pos};
    }
    if (cls == kPunct) {
        cursor_ = p + 1;
        TokenKind kind = TokenKind::bar;
        switch (*p) {
        case '{':
            kind = TokenKind::open_brace;
            break;
        case '}':
            kind = TokenKind::close_brace;
            break;
        case '[':
            kind = TokenKind::open_bracket;
            break;
        case ']':
            kind = TokenKind::close_bracket;
            break;
        case '(':
            kind = TokenKind::open_paren;
            break;
        case ')':
            kind = TokenKind::close_paren;
            break;
        default:
            break;
        }
        return {kind, std::string_view(start, 1), pos};
    }
    if (cls == kQuote) {
        ++p;
        while (p != end && *p != '"') {
            if (*p == '\0') fail(pos_of(p), "NUL byte inside a string (a binary file?)");
            if (*p == '\\' && p + 1 != end) ++p;
            if (*p == '\n') {
                ++line_;
                line_start_ = p + 1;
            }
            ++p;
        }
        if (p == end) fail(pos, "unterminated string: the file ends before its closing '\"'");
        cursor_ = p + 1;
        return {TokenKind::string, std::string_view(start, std::size_t(p + 1 - start)), pos};
    }
    fail(pos, "unexpected byte " + hex_byte(static_cast<unsigned char>(*p)) +
                  " (Inventor ASCII text has printable characters outside strings)");
}

std::size_t IvLexer::bytes_until(char c) const {
    const char* const end = text_.data() + text_.size();
    const void* hit = std::memchr(cursor_, c, std::size_t(end - cursor_));
    return std::size_t((hit ? static_cast<const char*>(hit) : end) - cursor_);
}

std::string IvLexer::describe(const Token& t) {
    switch (t.kind) {
    case TokenKind::end:
        return "end of file";
    case TokenKind::string:
        return "a string";
    case TokenKind::atom:
        return in_quotes(t.text);
    default:
        return in_quotes(t.text);
    }
}

float IvLexer::to_float(const Token& t, std::string_view what) const {
    if (t.kind != TokenKind::atom)
        fail(t.pos, "expected " + std::string(what) + ", found " + describe(t));
    std::string_view s = t.text;
    // Only the characters of a decimal number: from_chars alone would also take "inf", "nan"
    // and "infinity", which Inventor has no syntax for and which would poison the scene.
    bool ok = is_number_char(s[0]);
    for (std::size_t i = 1; ok && i < s.size(); ++i) ok = is_number_char(s[i]);
    if (!ok) {
        if (iequals(s, "nan") || iequals(s, "inf") || iequals(s, "-inf") ||
            iequals(s, "infinity") || iequals(s, "-infinity") || iequals(s, "+inf"))
            fail(t.pos, "expected " + std::string(what) + ", found " + in_quotes(s) +
                            ": NaN and infinity are not valid scene values");
        fail(t.pos, "expected " + std::string(what) + ", found " + in_quotes(s));
    }
    if (s[0] == '+') s.remove_prefix(1);
    float value = 0;
    const auto [stop, ec] =
        std::from_chars(s.data(), s.data() + s.size(), value, std::chars_format::general);
    if (ec == std::errc::result_out_of_range && stop == s.data() + s.size()) {
        // Too large or too small for a float: tell which by reading it as a double.
        const double d = std::strtod(std::string(s).c_str(), nullptr);
        if (std::fabs(d) > double(FLT_MAX))
            fail(t.pos, "number " + in_quotes(t.text) + " overflows a float (largest " +
                            "3.4e38) in " + std::string(what));
        return float(d);
    }
    if (ec != std::errc() || stop != s.data() + s.size() || s.empty())
        fail(t.pos, "malformed number " + in_quotes(t.text) + " in " + std::string(what));
    return value;
}

std::int32_t IvLexer::to_int32(const Token& t, std::string_view what) const {
    if (t.kind != TokenKind::atom)
        fail(t.pos, "expected " + std::string(what) + ", found " + describe(t));
    std::string_view s = t.text;
    if (s.size() > 1 && s[0] == '+') s.remove_prefix(1);
    std::int32_t value = 0;
    const auto [stop, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
    if (ec == std::errc::result_out_of_range)
        fail(t.pos, "integer " + in_quotes(t.text) + " is out of range (a 32-bit integer) in " +
                        std::string(what));
    if (ec != std::errc() || stop != s.data() + s.size())
        fail(t.pos, "expected " + std::string(what) + " (an integer), found " + in_quotes(t.text));
    return value;
}

std::string IvLexer::unquote(const Token& t) {
    const std::string_view body = t.text.substr(1, t.text.size() - 2);
    std::string out;
    out.reserve(body.size());
    for (std::size_t i = 0; i < body.size(); ++i) {
        if (body[i] == '\\' && i + 1 < body.size()) ++i;
        out += body[i];
    }
    return out;
}

} // namespace pips::scene
