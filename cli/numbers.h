#pragma once
// Checking the numbers and names given on the command line, before CLI11 converts them.
//
// CLI11 runs an option's validators on the text and turns a message they return into one line
// "OPTION: message" and exit code 2; an exception of any other type escapes it and ends the
// program. So these validators never throw: they parse the whole text with std::from_chars
// (no locale, no leading space or '+', no trailing junk), reject NaN and infinities, check the
// range, and say what was expected. A number they accept is written back in its plain decimal
// form, so that CLI11's own conversion (strtoll with base 0, which reads "010" as octal) reads
// the value they checked.

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <system_error>
#include <type_traits>

#include <CLI/CLI.hpp>

namespace pips::cli {

/// The text of a value as an error message shows it, quoted: bytes outside printable ASCII as
/// \xNN, and past kShownMax characters cut, with the length said (one readable line, whatever
/// was typed).
inline std::string shown(const std::string& text) {
    constexpr std::size_t kShownMax = 200;
    static const char* hex = "0123456789abcdef";
    std::string s;
    for (std::size_t i = 0; i < text.size() && i < kShownMax; ++i) {
        const unsigned char c = static_cast<unsigned char>(text[i]);
        if (c >= 0x20 && c < 0x7f) {
            s += char(c);
        } else {
            s += "\\x";
            s += hex[c >> 4];
            s += hex[c & 15];
        }
    }
    if (text.size() > kShownMax) s += "... (" + std::to_string(text.size()) + " characters)";
    return "'" + s + "'";
}

/// Parses all of `text` as a T; false when it is empty, malformed, has trailing characters or
/// does not fit T (out of range, or for floating point: NaN or infinite).
template <class T>
bool parse_number(const std::string& text, T& value) {
    const char* first = text.data();
    const char* last = first + text.size();
    const std::from_chars_result r = std::from_chars(first, last, value);
    if (r.ec != std::errc() || r.ptr != last || text.empty()) return false;
    if constexpr (std::is_floating_point_v<T>) return std::isfinite(value);
    return true;
}

/// An integer from lo to hi.
inline CLI::Validator integer_in(long long lo, long long hi) {
    return CLI::Validator(
        [lo, hi](std::string& text) -> std::string {
            long long n = 0;
            if (!parse_number(text, n) || n < lo || n > hi)
                return "must be an integer from " + std::to_string(lo) + " to " +
                       std::to_string(hi) + ", got " + shown(text);
            text = std::to_string(n);
            return {};
        },
        "INT in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
}

/// A seed: any integer from 0 to 2^bits - 1.
inline CLI::Validator seed_value(int bits = 64) {
    const std::uint64_t top =
        bits >= 64 ? std::numeric_limits<std::uint64_t>::max() : (std::uint64_t(1) << bits) - 1;
    return CLI::Validator(
        [top](std::string& text) -> std::string {
            std::uint64_t n = 0;
            if (!parse_number(text, n) || n > top)
                return "must be an integer from 0 to " + std::to_string(top) + ", got " +
                       shown(text);
            text = std::to_string(n);
            return {};
        },
        "UINT");
}

/// A finite number from lo to hi (lo excluded when open_below).
inline CLI::Validator real_in(double lo, double hi, bool open_below = false) {
    char range[96];
    std::snprintf(range, sizeof range, "%s%g, %g]", open_below ? "(" : "[", lo, hi);
    const std::string r = range;
    return CLI::Validator(
        [lo, hi, open_below, r](std::string& text) -> std::string {
            double v = 0;
            if (!parse_number(text, v) || v > hi || v < lo || (open_below && v == lo))
                return "must be a number in " + r + ", got " + shown(text);
            char plain[32];
            std::snprintf(plain, sizeof plain, "%.17g", v);
            text = plain;
            return {};
        },
        "FLOAT in " + r);
}

/// 1, 4, 16, ... up to `top` (a power of 4).
inline CLI::Validator power_of_4(int top) {
    std::string list;
    for (int p = 1; p <= top; p *= 4)
        list += (p == 1 ? "" : p == top ? " or " : ", ") + std::to_string(p);
    return CLI::Validator(
        [top, list](std::string& text) -> std::string {
            long long n = 0;
            if (parse_number(text, n))
                for (long long p = 1; p <= top; p *= 4)
                    if (n == p) {
                        text = std::to_string(n);
                        return {};
                    }
            return "must be " + list + ", got " + shown(text);
        },
        "N");
}

/// A perfect square from 1 to top.
inline CLI::Validator square_up_to(int top) {
    return CLI::Validator(
        [top](std::string& text) -> std::string {
            long long n = 0;
            if (parse_number(text, n) && n >= 1 && n <= top) {
                const long long r = std::llround(std::sqrt(double(n)));
                if (r * r == n) {
                    text = std::to_string(n);
                    return {};
                }
            }
            return "must be a square from 1 to " + std::to_string(top) + " (1, 4, 9, ...), got " +
                   shown(text);
        },
        "SQUARE");
}

/// --spp-min above --spp-max is a bad argument naming both (CLI11 checks each option alone).
inline void check_spp_range(int spp_min, int spp_max) {
    if (spp_min > spp_max)
        throw CLI::ValidationError("--spp-min", std::to_string(spp_min) + " exceeds --spp-max " +
                                                    std::to_string(spp_max));
}

/// Any text but the empty one (a file name, say).
inline CLI::Validator non_empty() {
    return CLI::Validator(
        [](std::string& text) -> std::string {
            return text.empty() ? std::string("must not be empty") : std::string();
        },
        "");
}

} // namespace pips::cli
