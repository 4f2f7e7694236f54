#include "render/font.h"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "core/error.h"

namespace cipg {

struct Font::Face {
  FT_Library library = nullptr;
  FT_Face face = nullptr;
  Face() = default;
  Face(const Face&) = delete;
  Face& operator=(const Face&) = delete;
  ~Face() {
    if (face) FT_Done_Face(face);
    if (library) FT_Done_FreeType(library);
  }
};

std::span<const char* const> default_font_paths() {
  static constexpr const char* kPaths[] = {
      "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",   // Debian, Ubuntu (fonts-dejavu-core)
      "/usr/share/fonts/dejavu-sans-fonts/DejaVuSans.ttf",  // Fedora
      "/usr/share/fonts/dejavu/DejaVuSans.ttf",             // older Fedora, CentOS
      "/usr/share/fonts/TTF/DejaVuSans.ttf",                // Arch
      "/usr/local/share/fonts/DejaVuSans.ttf",
      "/Library/Fonts/DejaVuSans.ttf",
  };
  return kPaths;
}

Font::Font(const std::string& path) : path_(path), face_(std::make_unique<Face>()) {
  auto fail = [&](const std::string& why) {
    throw InputError("font file '" + path + "' " + why +
                     "; frame text needs a TrueType or OpenType font such as DejaVuSans.ttf (Debian: fonts-dejavu-core)");
  };
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) fail("does not exist or is not a file");
  if (FT_Init_FreeType(&face_->library) != 0) fail("cannot be read: FreeType does not initialise");
  if (const FT_Error e = FT_New_Face(face_->library, path.c_str(), 0, &face_->face); e != 0)
    fail("is not a font FreeType can read (error " + std::to_string(e) + ")");
  if (!FT_IS_SCALABLE(face_->face)) fail("is a bitmap font; an outline font is needed");
  // capital height from the top of 'H', in font units
  if (FT_Load_Char(face_->face, 'H', FT_LOAD_NO_SCALE) == 0 && face_->face->units_per_EM > 0) {
    const double top = static_cast<double>(face_->face->glyph->metrics.horiBearingY);
    if (top > 0) cap_ratio_ = top / face_->face->units_per_EM;
  }
}

Font::~Font() = default;

std::unique_ptr<Font> Font::open_default() {
  if (const char* named = std::getenv(kFontEnvironmentVariable); named && *named)
    return std::make_unique<Font>(named);  // named explicitly: an unusable file is an error
  for (const char* path : default_font_paths()) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) continue;
    try {
      return std::make_unique<Font>(path);
    } catch (const InputError&) {
      // a damaged file: try the next place
    }
  }
  return nullptr;
}

std::string Font::name() const {
  const FT_Face f = face_->face;
  return std::string(f->family_name ? f->family_name : "?") + " " + (f->style_name ? f->style_name : "");
}

int Font::pixel_size(double cap_height) const {
  return std::max(1, static_cast<int>(std::lround(cap_height / cap_ratio_)));
}

void Font::set_size(int size) {
  if (size == current_size_) return;
  if (FT_Set_Pixel_Sizes(face_->face, 0, static_cast<FT_UInt>(size)) != 0)
    throw std::runtime_error("font '" + path_ + "': cannot set " + std::to_string(size) + " px");
  current_size_ = size;
}

const AtlasGlyph& Font::glyph(char32_t c, int size) {
  const uint64_t key = (static_cast<uint64_t>(size) << 32) | static_cast<uint64_t>(c);
  if (const auto it = glyphs_.find(key); it != glyphs_.end()) return it->second;
  if (std::find(sizes_.begin(), sizes_.end(), size) == sizes_.end()) {
    // a new size: rasterise printable ASCII and the middle dot at once, so that frames whose text
    // changes (step counts, returns) find their glyphs cached and allocate nothing
    sizes_.push_back(size);
    for (char32_t a = 32; a < 127; ++a) glyph(a, size);
    glyph(0xB7, size);
    if (const auto it = glyphs_.find(key); it != glyphs_.end()) return it->second;
  }
  set_size(size);
  AtlasGlyph g;
  const FT_Face f = face_->face;
  g.index = FT_Get_Char_Index(f, c);  // 0: the font's "missing glyph" box
  // light hinting: vertical only, so glyph shapes keep their design widths
  if (FT_Load_Glyph(f, g.index, FT_LOAD_RENDER | FT_LOAD_TARGET_LIGHT) != 0)
    return glyphs_.emplace(key, g).first->second;  // drawn as nothing
  const FT_GlyphSlot slot = f->glyph;
  const FT_Bitmap& bitmap = slot->bitmap;
  g.advance = static_cast<int>((slot->advance.x + 32) >> 6);
  if (bitmap.pixel_mode == FT_PIXEL_MODE_GRAY && bitmap.width > 0 && bitmap.rows > 0) {
    g.width = static_cast<int>(bitmap.width);
    g.height = static_cast<int>(bitmap.rows);
    g.left = slot->bitmap_left;
    g.top = -slot->bitmap_top;
    // shelf packing with a one-texel gap; the atlas grows downward by doubling
    if (shelf_x_ + g.width + 1 > kAtlasWidth) {
      shelf_y_ += shelf_height_ + 1;
      shelf_x_ = 0;
      shelf_height_ = 0;
    }
    if (g.width + 1 > kAtlasWidth) throw std::runtime_error("font: a glyph of " + std::to_string(size) + " px is wider than the atlas");
    while (shelf_y_ + g.height + 1 > atlas_height_) {
      atlas_height_ = std::max(128, 2 * atlas_height_);
      atlas_.resize(static_cast<size_t>(kAtlasWidth) * static_cast<size_t>(atlas_height_));
    }
    g.atlas_x = shelf_x_;
    g.atlas_y = shelf_y_;
    for (int row = 0; row < g.height; ++row)
      std::memcpy(&atlas_[static_cast<size_t>(g.atlas_y + row) * kAtlasWidth + static_cast<size_t>(g.atlas_x)],
                  bitmap.buffer + static_cast<ptrdiff_t>(row) * bitmap.pitch, static_cast<size_t>(g.width));
    shelf_x_ += g.width + 1;
    shelf_height_ = std::max(shelf_height_, g.height);
    ++version_;
  }
  return glyphs_.emplace(key, g).first->second;
}

int Font::kerning(unsigned left, unsigned right, int size) {
  if (!FT_HAS_KERNING(face_->face) || left == 0 || right == 0) return 0;
  set_size(size);
  FT_Vector delta{0, 0};
  if (FT_Get_Kerning(face_->face, left, right, FT_KERNING_DEFAULT, &delta) != 0) return 0;
  return static_cast<int>(delta.x >> 6);  // grid-fitted: whole pixels
}

TextInk Font::measure(std::string_view text, int size) {
  TextInk ink;
  bool any = false;
  int pen = 0;
  unsigned previous = 0;
  for (size_t at = 0; at < text.size();) {
    const AtlasGlyph& g = glyph(next_code_point(text, at), size);
    pen += kerning(previous, g.index, size);
    if (g.width > 0) {
      ink.left = any ? std::min(ink.left, pen + g.left) : pen + g.left;
      ink.right = any ? std::max(ink.right, pen + g.left + g.width) : pen + g.left + g.width;
      any = true;
    }
    pen += g.advance;
    previous = g.index;
  }
  return ink;
}

double Font::text_width(std::string_view text, double cap_height) {
  const TextInk ink = measure(text, pixel_size(cap_height));
  return ink.right - ink.left;
}

char32_t next_code_point(std::string_view text, size_t& at) {
  const auto byte = [&](size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char b0 = byte(at);
  if (b0 < 0x80) {
    ++at;
    return b0;
  }
  const int extra = (b0 >> 5) == 0x6 ? 1 : (b0 >> 4) == 0xE ? 2 : (b0 >> 3) == 0x1E ? 3 : -1;
  if (extra < 0 || at + static_cast<size_t>(extra) >= text.size()) {
    ++at;
    return 0xFFFD;
  }
  char32_t c = b0 & (0x3F >> extra);
  for (int k = 1; k <= extra; ++k) {
    const unsigned char b = byte(at + static_cast<size_t>(k));
    if ((b & 0xC0) != 0x80) {
      ++at;
      return 0xFFFD;
    }
    c = (c << 6) | (b & 0x3F);
  }
  at += static_cast<size_t>(extra) + 1;
  return c;
}

}  // namespace cipg
