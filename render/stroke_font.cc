#include "render/stroke_font.h"

#include <array>

namespace cipg {
namespace {

// Octagonal "engineering" letterforms: corners chamfered by 2 units. Drawn on the 8 x 12 grid.
constexpr std::array<std::string_view, 128> make_table() {
  std::array<std::string_view, 128> t{};
  t['0'] = "2060828a6c2c0a0220 2369";
  t['1'] = "2a4c40 2060";
  t['2'] = "0a2c6c8a870080";
  t['3'] = "0a2c6c8a88668482602002 3666";
  t['4'] = "606c0484";
  t['5'] = "8c0c07678582602002";
  t['6'] = "7c3c090220608285672705";
  t['7'] = "0c8c30";
  t['8'] = "26080a2c6c8a886626 2604022060828466";
  t['9'] = "1050838a6c2c0a07256587";
  t['A'] = "004c80 1373";
  t['B'] = "000c6c8a886606 6684826000";
  t['C'] = "8a6c2c0a02206082";
  t['D'] = "000c5c89835000";
  t['E'] = "8c0c0080 0666";
  t['F'] = "8c0c00 0666";
  t['G'] = "8a6c2c0a022060828646";
  t['H'] = "000c 808c 0686";
  t['I'] = "404c 2060 2c6c";
  t['J'] = "4c8c82602002";
  t['K'] = "000c 048c 3780";
  t['L'] = "0c0080";
  t['M'] = "000c468c80";
  t['N'] = "000c808c";
  t['O'] = "2060828a6c2c0a0220";
  t['P'] = "000c6c8a886606";
  t['Q'] = "2060828a6c2c0a0220 5380";
  t['R'] = "000c6c8a886606 4680";
  t['S'] = "8a6c2c0a0826668482602002";
  t['T'] = "0c8c 404c";
  t['U'] = "0c022060828c";
  t['V'] = "0c408c";
  t['W'] = "0c2046608c";
  t['X'] = "008c 0c80";
  t['Y'] = "0c468c 4640";
  t['Z'] = "0c8c0080";
  t['.'] = "4041";
  t[','] = "4230";
  t['-'] = "2666";
  t['+'] = "2666 4448";
  t['='] = "2464 2868";
  t['_'] = "0080";
  t[':'] = "4344 4849";
  t[';'] = "4849 4330";
  t['/'] = "107c";
  t['\\'] = "1c70";
  t['('] = "5c3a3250";
  t[')'] = "3c5a5230";
  t['['] = "5c3c3050";
  t[']'] = "3c5c5030";
  t['<'] = "7a1672";
  t['>'] = "1a7612";
  t['%'] = "008c 0c2c2a0a0c 6080826260";
  t['*'] = "4349 1874 1478";
  t['\''] = "4c4a";
  t['"'] = "2c2a 6c6a";
  t['!'] = "4c44 4041";
  t['?'] = "0a2c6c8a884543 4041";
  t['|'] = "404c";
  t['#'] = "2a22 6a62 0868 0464";
  t['^'] = "284c68";
  t['~'] = "05276587";
  t['$'] = "8a6c2c0a0826668482602002 404c";
  t[' '] = "";
  return t;
}

constexpr std::array<std::string_view, 128> kGlyphs = make_table();

}  // namespace

std::string_view glyph_strokes(char c) {
  if (c >= 'a' && c <= 'z') c = static_cast<char>(c - 'a' + 'A');
  const auto index = static_cast<unsigned char>(c);
  if (index >= kGlyphs.size() || (kGlyphs[index].empty() && c != ' ')) return kGlyphs['?'];
  return kGlyphs[index];
}

double text_width(std::string_view text, double cap_height) {
  if (text.empty()) return 0;
  const double units = kFontAdvance * static_cast<double>(text.size() - 1) + 8 + kFontStroke;
  return units * cap_height / kFontCapHeight;
}

}  // namespace cipg
