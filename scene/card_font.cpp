#include "scene/card_font.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include "core/error.h"

// Debian's libstb also ships these functions compiled, but only pips_core links it; a private
// (static) copy here keeps the scene library free of that link and of symbol clashes.
#define STBTT_STATIC
#define STB_TRUETYPE_IMPLEMENTATION
#include <stb/stb_truetype.h>

namespace pips::scene {

struct Font::Data {
    std::vector<unsigned char> bytes;
    stbtt_fontinfo info{};
    float cap_units = 0; ///< the height of 'H' in font units
};

Font::Font(const std::string& path) : path_(path) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec))
        throw Error(path + ": font file not found (the cards use DejaVu from the Debian package "
                           "fonts-dejavu-core)");
    std::ifstream in(path, std::ios::binary);
    auto data = std::make_shared<Data>();
    data->bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    if (!in.good() && !in.eof()) throw Error(path + ": cannot read the font file");
    if (data->bytes.size() < 12 || data->bytes.size() > std::size_t(INT_MAX))
        throw Error(path + ": not a TrueType font");
    const int offset = stbtt_GetFontOffsetForIndex(data->bytes.data(), 0);
    if (offset < 0 || !stbtt_InitFont(&data->info, data->bytes.data(), offset))
        throw Error(path + ": not a TrueType font");
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    if (!stbtt_GetCodepointBox(&data->info, 'H', &x0, &y0, &x1, &y1) || y1 <= 0)
        throw Error(path + ": the font has no letter H");
    data->cap_units = float(y1);
    data_ = std::move(data);
}

CoverageMask Font::text(std::string_view text, float cap_height, float squeeze) const {
    const stbtt_fontinfo* info = &data_->info;
    const float sy = cap_height / data_->cap_units;
    const float sx = sy * squeeze;

    struct Placed {
        int codepoint;
        float shift;
        int x, x0, y0, x1, y1; ///< whole-pixel pen position and the glyph box relative to it
    };
    std::vector<Placed> glyphs;
    float pen = 0;
    int lo_x = INT_MAX, lo_y = INT_MAX, hi_x = INT_MIN, hi_y = INT_MIN;
    for (std::size_t k = 0; k < text.size(); ++k) {
        const int cp = static_cast<unsigned char>(text[k]);
        Placed g{cp, pen - std::floor(pen), int(std::floor(pen)), 0, 0, 0, 0};
        stbtt_GetCodepointBitmapBoxSubpixel(info, cp, sx, sy, g.shift, 0.0f, &g.x0, &g.y0, &g.x1,
                                            &g.y1);
        if (g.x1 > g.x0 && g.y1 > g.y0) {
            glyphs.push_back(g);
            lo_x = std::min(lo_x, g.x + g.x0), hi_x = std::max(hi_x, g.x + g.x1);
            lo_y = std::min(lo_y, g.y0), hi_y = std::max(hi_y, g.y1);
        }
        int advance = 0, bearing = 0;
        stbtt_GetCodepointHMetrics(info, cp, &advance, &bearing);
        pen += float(advance) * sx;
        if (k + 1 < text.size())
            pen += float(stbtt_GetCodepointKernAdvance(info, cp, (unsigned char)text[k + 1])) * sx;
    }
    CoverageMask m;
    if (glyphs.empty()) return m;
    m.x0 = lo_x, m.y0 = lo_y, m.width = hi_x - lo_x, m.height = hi_y - lo_y;
    m.alpha.assign(std::size_t(m.width) * std::size_t(m.height), 0.0f);
    std::vector<unsigned char> bitmap;
    for (const Placed& g : glyphs) {
        const int w = g.x1 - g.x0, h = g.y1 - g.y0;
        bitmap.assign(std::size_t(w) * std::size_t(h), 0);
        stbtt_MakeCodepointBitmapSubpixel(info, bitmap.data(), w, h, w, sx, sy, g.shift, 0.0f,
                                          g.codepoint);
        for (int j = 0; j < h; ++j)
            for (int i = 0; i < w; ++i) {
                float& a = m.alpha[std::size_t(g.y0 + j - m.y0) * std::size_t(m.width) +
                                   std::size_t(g.x + g.x0 + i - m.x0)];
                // Neighbouring glyphs may overlap by a pixel: coverage adds, up to full.
                a = std::min(1.0f,
                             a + float(bitmap[std::size_t(j) * std::size_t(w) + std::size_t(i)]) /
                                     255.0f);
            }
    }
    return m;
}

const Font& card_font() {
    static const Font font(kCardFontPath);
    return font;
}

} // namespace pips::scene
