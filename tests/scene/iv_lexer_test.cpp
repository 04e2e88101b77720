// scene/iv_lexer.h: tokens with positions, the header, numbers and what is refused.

#include <vector>

#include "scene/iv_lexer.h"
#include "tests/support/scene_text.h"

#include "catch2/catch.hpp"

using namespace pips;
using namespace pips::scene;
using pips::test::error_of;

namespace {

std::vector<Token> tokens(IvLexer lx) {
    std::vector<Token> out;
    for (;;) {
        const Token t = lx.next();
        out.push_back(t);
        if (t.kind == TokenKind::end) return out;
    }
}

std::vector<Token> tokens_of(const std::string& body) {
    return tokens(IvLexer::for_file("#Inventor V2.1 ascii\n" + body, "t.iv"));
}

} // namespace

TEST_CASE("tokens carry kind, text, line and column", "[iv][lexer]") {
    const auto t = tokens_of("Separator {\n  Cube { width 2.5 }  # a comment, with { braces\n}\n");
    REQUIRE(t.size() == 9);
    CHECK(t[0].kind == TokenKind::atom);
    CHECK(t[0].text == "Separator");
    CHECK(t[0].pos.line == 2);
    CHECK(t[0].pos.column == 1);
    CHECK(t[1].kind == TokenKind::open_brace);
    CHECK(t[1].pos.column == 11);
    CHECK(t[2].text == "Cube");
    CHECK(t[2].pos.line == 3);
    CHECK(t[2].pos.column == 3);
    CHECK(t[4].text == "width");
    CHECK(t[5].text == "2.5");
    CHECK(t[5].pos.column == 16);
    CHECK(t[6].kind == TokenKind::close_brace);
    CHECK(t[7].kind == TokenKind::close_brace);
    CHECK(t[7].pos.line == 4);
    CHECK(t[8].kind == TokenKind::end);
}

TEST_CASE("commas are whitespace and punctuation splits atoms", "[iv][lexer]") {
    const auto t = tokens_of("[1,2 ,3]( A|B )");
    std::vector<TokenKind> kinds;
    for (const Token& x : t) kinds.push_back(x.kind);
    using K = TokenKind;
    CHECK(kinds == std::vector<K>{K::open_bracket, K::atom, K::atom, K::atom, K::close_bracket,
                                  K::open_paren, K::atom, K::bar, K::atom, K::close_paren, K::end});
    CHECK(t[3].text == "3");
    CHECK(t[3].pos.column == 7);
}

TEST_CASE("strings keep escapes until unquoted and may span lines", "[iv][lexer]") {
    const auto t = tokens_of("\"a \\\"quoted\\\" \\\\ word\"\n\"two\nlines\" x");
    REQUIRE(t[0].kind == TokenKind::string);
    CHECK(IvLexer::unquote(t[0]) == "a \"quoted\" \\ word");
    CHECK(IvLexer::unquote(t[1]) == "two\nlines");
    CHECK(t[2].text == "x");
    CHECK(t[2].pos.line == 4);
    CHECK(t[2].pos.column == 8);
    CHECK(error_of([] { tokens_of("Info { string \"never closed }\n"); }) ==
          "t.iv:2:15: unterminated string: the file ends before its closing '\"'");
}

TEST_CASE("the header: V2.1, V2.0 and V1.0 ascii, CRLF; binary and others refused", "[iv][lexer]") {
    for (const char* h : {"#Inventor V2.1 ascii\n", "#Inventor V2.0 ascii\n",
                          "#Inventor V1.0 ascii\r\n", "#Inventor V2.1 ascii   \n"}) {
        INFO(h);
        const auto t = tokens(IvLexer::for_file(std::string(h) + "Cube", "t.iv"));
        REQUIRE(t.size() == 2);
        CHECK(t[0].text == "Cube");
        CHECK(t[0].pos.line == 2);
    }
    CHECK(tokens(IvLexer::for_file("#Inventor V2.1 ascii", "t.iv")).size() == 1);
    CHECK(IvLexer::for_file("#Inventor V2.0 ascii\n", "t.iv").version() == "V2.0");
    CHECK(error_of([] { IvLexer::for_file("", "e.iv"); }) ==
          "e.iv:1:1: empty file: expected the header '#Inventor V2.1 ascii' on line 1");
    CHECK(error_of([] {
              IvLexer::for_file("#Inventor V2.1 binary\n\x01\x02", "b.iv");
          }).find("b.iv:1:1: binary Open Inventor file") == 0);
    CHECK(error_of([] {
              IvLexer::for_file(std::string("\x7f"
                                            "ELF\0\0\0",
                                            7),
                                "x.iv");
          }) == "x.iv:1:1: a binary file, not an Open Inventor ASCII scene (expected the header "
                "'#Inventor V2.1 ascii')");
    CHECK(error_of([] {
              IvLexer::for_file("#VRML V1.0 ascii\n", "v.iv");
          }).find("v.iv:1:1: not an Open Inventor file") == 0);
    CHECK(error_of([] { IvLexer::for_file("#Inventor V3.0 ascii\n", "v.iv"); }) ==
          "v.iv:1:1: unsupported Inventor version 'V3.0': expected '#Inventor V2.1 ascii' (or "
          "V2.0, V1.0)");
}

TEST_CASE("bytes that are not text are refused where they are", "[iv][lexer]") {
    CHECK(error_of([] { tokens_of(std::string("Cube {\n  \0 }", 11)); }) ==
          "t.iv:3:3: unexpected byte 0x00 (Inventor ASCII text has printable characters "
          "outside strings)");
    CHECK(error_of([] { tokens_of("Cube \xc3\xa9"); }).find("t.iv:2:6: unexpected byte 0xc3") == 0);
}

TEST_CASE("numbers: sign, exponent; NaN, infinity and overflow refused", "[iv][lexer]") {
    auto value = [](const std::string& text) {
        IvLexer lx = IvLexer::for_fragment(text, "n");
        return lx.to_float(lx.next(), "a number");
    };
    auto fails = [&](const std::string& text) { return error_of([&] { value(text); }); };
    CHECK(value("1") == 1.0f);
    CHECK(value("-2.5") == -2.5f);
    CHECK(value("+.5") == 0.5f);
    CHECK(value("1e3") == 1000.0f);
    CHECK(value("-1.25E-2") == -0.0125f);
    CHECK(value("3.4e38") == 3.4e38f);
    // Below the float range: rounds to 0 (or a denormal), like strtof; not an error.
    CHECK(value("1e-60") == 0.0f);
    CHECK(value("-1e-60") == 0.0f);
    CHECK(value("1e-40") > 0.0f);
    CHECK(fails("1e39") == "n:1:1: number '1e39' overflows a float (largest 3.4e38) in a number");
    CHECK(fails("-1e400").find("overflows a float") != std::string::npos);
    CHECK(fails("nan") ==
          "n:1:1: expected a number, found 'nan': NaN and infinity are not valid scene values");
    CHECK(fails("inf").find("NaN and infinity") != std::string::npos);
    CHECK(fails("-Infinity").find("NaN and infinity") != std::string::npos);
    CHECK(fails("0x1p3") == "n:1:1: expected a number, found '0x1p3'");
    CHECK(fails("1.2.3") == "n:1:1: malformed number '1.2.3' in a number");
    CHECK(fails("1e") == "n:1:1: malformed number '1e' in a number");
    CHECK(fails("-") == "n:1:1: malformed number '-' in a number");
    CHECK(fails("{") == "n:1:1: expected a number, found '{'");
    CHECK(fails("") == "n:1:1: expected a number, found end of file");
}

TEST_CASE("integers are 32-bit", "[iv][lexer]") {
    auto value = [](const std::string& text) {
        IvLexer lx = IvLexer::for_fragment(text, "n");
        return lx.to_int32(lx.next(), "an index");
    };
    CHECK(value("2147483647") == 2147483647);
    CHECK(value("-2147483648") == -2147483647 - 1);
    CHECK(value("+7") == 7);
    CHECK(error_of([&] { value("2147483648"); }) ==
          "n:1:1: integer '2147483648' is out of range (a 32-bit integer) in an index");
    CHECK(error_of([&] { value("1.5"); }) == "n:1:1: expected an index (an integer), found '1.5'");
}
