#pragma once
// A tiny built-in monospace stroke font (digits, upper-case letters, common symbols): the fallback
// for frame text when no outline font file is found (font.h). Lower-case letters are drawn as
// upper case.
//
// Glyphs live on a grid of font units: x in [0, 8], y in [0, 12] (y up, baseline 0, cap height 12).
// A glyph is a list of polylines; each is stroked kFontStroke units wide with square caps.

#include <string_view>

namespace cipg {

inline constexpr double kFontCapHeight = 12;  ///< font units from baseline to the top of a capital
inline constexpr double kFontAdvance = 11;    ///< font units from one glyph origin to the next
inline constexpr double kFontStroke = 1.7;    ///< stroke width, font units

/// The strokes of character `c`: polylines separated by ' ', each point two characters "xy" with
/// digits 0-9 and a, b, c for 10, 11, 12. Space gives ""; a character without a glyph gives '?'.
std::string_view glyph_strokes(char c);

/// Decodes one coordinate character of glyph_strokes ('0'-'9', 'a'-'c') into font units.
constexpr int glyph_coordinate(char c) { return c <= '9' ? c - '0' : 10 + (c - 'a'); }

/// Width of `text` drawn with cap height `cap_height` (same unit as cap_height), ink only.
double text_width(std::string_view text, double cap_height);

}  // namespace cipg
