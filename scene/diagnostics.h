#pragma once
// Where in a scene file something is, how a problem there is reported (an Error that ends the
// read, or a Warning that does not), and the spelling suggestions both use.

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <string_view>

namespace pips::scene {

/// A place in a text file: 1-based line, and 1-based column counted in bytes (a tab is one).
struct SourcePos {
    int line = 0;
    int column = 0;
};

/// Something in the input that is read but probably not what its author meant (an unknown name
/// flag, a flag with no effect, a second camera). The read goes on.
struct Warning {
    std::string file;
    SourcePos pos;
    std::string message;
};

/// Receives warnings as they are found; an empty function drops them.
using WarningSink = std::function<void(const Warning&)>;

/// "file:line:col: warning: message", the form compilers use, so editors can jump to it;
/// "file: warning: message" for a warning about no line of the file (pos.line 0).
std::string format_warning(const Warning& w);

/// Throws pips::Error("file:line:col: what"). Every read error goes through here.
[[noreturn]] void fail_at(const std::string& file, SourcePos pos, const std::string& what);

/// A token or word as error messages show it: in single quotes, cut after 40 bytes, with bytes
/// that are not printable ASCII written as \xNN.
std::string in_quotes(std::string_view text);

/// The candidate closest to `word` by edit distance (case-insensitive), if it is within 1 edit
/// for words of up to 3 letters and max(2, |word| / 3) for longer ones; empty otherwise. For
/// "did you mean" hints.
std::string_view closest_match(std::string_view word, std::span<const std::string_view> candidates);

/// " (did you mean 'X'?)" when there is a close candidate, else "".
std::string did_you_mean(std::string_view word, std::span<const std::string_view> candidates);

/// ASCII case-insensitive equality.
bool iequals(std::string_view a, std::string_view b);

} // namespace pips::scene
