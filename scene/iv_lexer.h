#pragma once
// The tokens of an Open Inventor ASCII file (Inventor Mentor, ch. 11 "File Format"; the
// Inventor 2.1 file format reference), each with its line and column.
//
// Whitespace is blanks, tabs, line ends and ','; '#' starts a comment to the end of the line.
// Tokens are the punctuation { } [ ] ( | ), quoted strings, and atoms: maximal runs of other
// printable characters (names, numbers, enum values), classified by whoever reads them, so that
// a message can say "expected a number, found 'x1'" with the whole run.

#include <cstdint>
#include <string>
#include <string_view>

#include "scene/diagnostics.h"

namespace pips::scene {

enum class TokenKind : std::uint8_t {
    end,
    atom,
    string,
    open_brace,
    close_brace,
    open_bracket,
    close_bracket,
    open_paren,
    close_paren,
    bar,
};

struct Token {
    TokenKind kind = TokenKind::end;
    std::string_view text; ///< an atom's characters; a string with its quotes; empty at the end
    SourcePos pos;
};

class IvLexer {
public:
    /// A whole file: checks the header line ("#Inventor V2.1 ascii", V2.0 or V1.0) and starts
    /// after it. Throws for an empty file, a binary Inventor file, or anything else.
    static IvLexer for_file(std::string_view text, std::string file);
    /// Text without a header, e.g. a field default; `name` stands for the file in messages.
    static IvLexer for_fragment(std::string_view text, std::string name);

    /// The next token, consumed. After the end it keeps returning the end token.
    Token next() {
        if (has_peeked_) {
            has_peeked_ = false;
            return peeked_;
        }
        return scan();
    }
    const Token& peek() {
        if (!has_peeked_) {
            peeked_ = scan();
            has_peeked_ = true;
        }
        return peeked_;
    }

    /// Bytes from the current position to the next `c` (or to the end), peeked token aside:
    /// a cheap upper bound on what a bracketed list can hold, to size it once.
    std::size_t bytes_until(char c) const;

    const std::string& file() const { return file_; }
    /// The header's version, "V2.1", "V2.0" or "V1.0" (empty for a fragment).
    const std::string& version() const { return version_; }

    [[noreturn]] void fail(SourcePos pos, const std::string& what) const {
        fail_at(file_, pos, what);
    }
    /// What a token is, for messages: "'Materail'", "a string", "'{'", "end of file".
    static std::string describe(const Token& t);

    /// A decimal number (sign, digits, point, exponent) as a float. NaN, infinity, hex, and
    /// values beyond the float range are errors; values below it become 0 or a denormal, as
    /// strtof rounds them. `what` names the value in the message ("a number of coordIndex").
    float to_float(const Token& t, std::string_view what) const;
    /// A decimal integer in int32 range.
    std::int32_t to_int32(const Token& t, std::string_view what) const;
    /// A string token's contents: backslash escapes the next character (\" and \\).
    static std::string unquote(const Token& t);

private:
    IvLexer(std::string_view text, std::string file) : text_(text), file_(std::move(file)) {}
    Token scan();
    SourcePos pos_of(const char* p) const { return {line_, int(p - line_start_) + 1}; }

    std::string_view text_;
    std::string file_;
    std::string version_;
    const char* cursor_ = nullptr;
    const char* line_start_ = nullptr;
    int line_ = 1;
    Token peeked_;
    bool has_peeked_ = false;
};

} // namespace pips::scene
