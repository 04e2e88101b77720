#pragma once
// A TrueType font for the rank letters of the generated cards, rasterised by stb_truetype.

#include <memory>
#include <string>
#include <string_view>

#include "scene/card_suits.h"

namespace pips::scene {

/// The font the cards use: DejaVu Serif Bold from Debian's fonts-dejavu-core (free, under the
/// Bitstream Vera licence).
inline constexpr const char* kCardFontPath =
    "/usr/share/fonts/truetype/dejavu/DejaVuSerif-Bold.ttf";

/// A TrueType font file, read once; rendering from it is const and thread-safe.
class Font {
public:
    /// Reads the font at path. Throws pips::Error naming the path (and, for a missing file, the
    /// Debian package fonts-dejavu-core that holds the default one) if it cannot be read or is
    /// not a TrueType font.
    explicit Font(const std::string& path);

    /// The coverage of `text` (ASCII, one line) set with capital letters `cap_height` pixels
    /// tall and widths scaled by `squeeze` (1 = the font's own proportions). The mask's origin
    /// (x0, y0) is relative to the pen start on the baseline and is trimmed to the ink.
    CoverageMask text(std::string_view text, float cap_height, float squeeze = 1.0f) const;

    const std::string& path() const { return path_; }

private:
    struct Data;
    std::string path_;
    std::shared_ptr<const Data> data_;
};

/// The font at kCardFontPath, read on first use (throws pips::Error then if it is missing).
const Font& card_font();

} // namespace pips::scene
