#include "scene/diagnostics.h"

#include <algorithm>
#include <vector>

#include "core/error.h"

namespace pips::scene {

namespace {

char lower(char c) {
    return c >= 'A' && c <= 'Z' ? char(c - 'A' + 'a') : c;
}

/// Levenshtein distance, case-insensitive, with one row of memory.
std::size_t edit_distance(std::string_view a, std::string_view b) {
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        std::size_t diagonal = row[0];
        row[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const std::size_t up = row[j];
            const std::size_t cost = lower(a[i - 1]) == lower(b[j - 1]) ? 0 : 1;
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + cost});
            diagonal = up;
        }
    }
    return row[b.size()];
}

} // namespace

std::string format_warning(const Warning& w) {
    if (w.pos.line <= 0) return w.file + ": warning: " + w.message; // about the whole file
    return w.file + ":" + std::to_string(w.pos.line) + ":" + std::to_string(w.pos.column) +
           ": warning: " + w.message;
}

void fail_at(const std::string& file, SourcePos pos, const std::string& what) {
    throw Error(file + ":" + std::to_string(pos.line) + ":" + std::to_string(pos.column) + ": " +
                what);
}

std::string in_quotes(std::string_view text) {
    constexpr std::size_t kMax = 40;
    std::string out = "'";
    for (std::size_t i = 0; i < text.size() && i < kMax; ++i) {
        const auto c = static_cast<unsigned char>(text[i]);
        if (c >= 0x20 && c < 0x7f) {
            out += char(c);
        } else {
            static const char* hex = "0123456789abcdef";
            out += "\\x";
            out += hex[c >> 4];
            out += hex[c & 15];
        }
    }
    if (text.size() > kMax) out += "...";
    return out + "'";
}

bool iequals(std::string_view a, std::string_view b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
        if (lower(a[i]) != lower(b[i])) return false;
    return true;
}

std::string_view closest_match(std::string_view word,
                               std::span<const std::string_view> candidates) {
    // Long garbage tokens would make this quadratic for nothing: no name we suggest is that long.
    if (word.empty() || word.size() > 64) return {};
    // One edit for short words; longer ones may have two (a swapped pair of letters) or a third
    // of their length.
    const std::size_t limit = word.size() <= 3 ? 1 : std::max<std::size_t>(2, word.size() / 3);
    std::string_view best;
    std::size_t best_distance = limit + 1;
    for (std::string_view c : candidates) {
        const std::size_t d = edit_distance(word, c);
        if (d < best_distance) {
            best = c;
            best_distance = d;
        }
    }
    return best;
}

std::string did_you_mean(std::string_view word, std::span<const std::string_view> candidates) {
    const std::string_view m = closest_match(word, candidates);
    if (m.empty()) return {};
    return " (did you mean '" + std::string(m) + "'?)";
}

} // namespace pips::scene
