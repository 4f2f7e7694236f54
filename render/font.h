#pragma once
// Frame text from an outline font (DejaVu Sans by default) through FreeType: each glyph is
// rasterised once per pixel size, anti-aliased (8-bit coverage), into an atlas that the renderer
// uploads as a one-channel texture; text is then one pixel-aligned quad per glyph. The FreeType
// headers stay inside font.cc.

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace cipg {

/// Environment variable naming a font file that replaces the default search.
inline constexpr const char* kFontEnvironmentVariable = "CIPG_FONT";

/// Where DejaVu Sans is looked for, in order (Debian/Ubuntu, Fedora, Arch, a local install, macOS).
std::span<const char* const> default_font_paths();

/// A glyph placed in the atlas, in whole pixels.
struct AtlasGlyph {
  int left = 0, top = 0;             ///< ink box's top-left relative to the pen on the baseline (y down)
  int width = 0, height = 0;         ///< ink box size; 0 for blank glyphs (space)
  int atlas_x = 0, atlas_y = 0;      ///< the ink box's top-left texel in the atlas
  int advance = 0;                   ///< pen advance to the next glyph
  unsigned index = 0;                ///< the font's glyph index (for kerning)
};

/// Horizontal extent of a text's ink relative to the pen's start, whole pixels.
struct TextInk {
  int left = 0, right = 0;
};

/// An outline font and its glyph atlas. Not thread-safe; one per Renderer.
class Font {
 public:
  /// Opens the font file at `path`; throws InputError naming the path when it is missing or not a
  /// font FreeType can read.
  explicit Font(const std::string& path);
  ~Font();
  Font(const Font&) = delete;
  Font& operator=(const Font&) = delete;

  /// The font named by $CIPG_FONT (an InputError if that file is unusable), else the first of
  /// default_font_paths() that opens; nullptr when none does.
  static std::unique_ptr<Font> open_default();

  /// The file this font was read from.
  const std::string& path() const { return path_; }
  /// Family and style, e.g. "DejaVu Sans Book".
  std::string name() const;

  /// Pixel size (em) that gives capitals of `cap_height` pixels, rounded to a whole pixel.
  int pixel_size(double cap_height) const;
  /// The glyph of Unicode code point `c` at `size` pixels per em, rasterised on first use.
  const AtlasGlyph& glyph(char32_t c, int size);
  /// Horizontal kerning between two glyph indices at `size`, whole pixels (0 without a kern table).
  int kerning(unsigned left, unsigned right, int size);
  /// Ink extent of UTF-8 `text` at `size` pixels per em (kerned).
  TextInk measure(std::string_view text, int size);
  /// Width of the ink of UTF-8 `text` at capital height `cap_height` pixels.
  double text_width(std::string_view text, double cap_height);

  /// The atlas: atlas_width() x atlas_height() coverage bytes, rows top-down.
  const std::vector<uint8_t>& atlas() const { return atlas_; }
  /// Atlas width, texels.
  int atlas_width() const { return kAtlasWidth; }
  /// Atlas height, texels (grows by doubling as glyphs are added).
  int atlas_height() const { return atlas_height_; }
  /// Incremented whenever glyphs were added, so the renderer knows to upload the atlas again.
  uint64_t atlas_version() const { return version_; }

 private:
  static constexpr int kAtlasWidth = 512;
  struct Face;
  void set_size(int size);

  std::string path_;
  std::unique_ptr<Face> face_;
  int current_size_ = 0;
  double cap_ratio_ = 0.73;  // capital height / em, from the font's 'H'
  std::unordered_map<uint64_t, AtlasGlyph> glyphs_;
  std::vector<int> sizes_;  // sizes whose ASCII glyphs are in the atlas
  std::vector<uint8_t> atlas_;
  int atlas_height_ = 0;
  int shelf_x_ = 0, shelf_y_ = 0, shelf_height_ = 0;  // the row being filled
  uint64_t version_ = 0;
};

/// Decodes the next code point of UTF-8 `text` at `at` and advances `at`; malformed bytes give
/// U+FFFD and advance by one.
char32_t next_code_point(std::string_view text, size_t& at);

}  // namespace cipg
