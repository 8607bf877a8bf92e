// SPDX-License-Identifier: MIT
// Text with FreeType, blended onto the image on the CPU after the GL read-back: glyphs are
// anti-aliased by FreeType itself, so text looks the same whatever multisampling GL offers.
#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <unistd.h>

#include "bristle/render/render.h"
#include "layout.h"

namespace bristle::render {
namespace {

/// DejaVu Sans from fonts-dejavu-core, where Debian and most distributions put it.
std::filesystem::path DefaultFont() {
  static const char* const kCandidates[] = {
      "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
      "/usr/share/fonts/dejavu/DejaVuSans.ttf",
      "/usr/share/fonts/TTF/DejaVuSans.ttf",
      "/usr/local/share/fonts/DejaVuSans.ttf",
  };
  for (const char* candidate : kCandidates)
    if (::access(candidate, R_OK) == 0) return candidate;
  throw RenderError(
      "no font for text: DejaVu Sans not found (install fonts-dejavu-core, set a font path, or turn text off)");
}

/// FreeType objects are not thread-safe, so each thread keeps its own library and faces.
class FontCache {
 public:
  FontCache() {
    if (FT_Init_FreeType(&m_library) != 0) throw RenderError("FreeType: could not initialise");
  }
  ~FontCache() {
    for (auto& [path, face] : m_faces) FT_Done_Face(face);
    FT_Done_FreeType(m_library);
  }
  FontCache(const FontCache&) = delete;
  FontCache& operator=(const FontCache&) = delete;

  FT_Face Face(const std::filesystem::path& requested, int pixelHeight) {
    const std::filesystem::path path = requested.empty() ? DefaultFont() : requested;
    auto it = m_faces.find(path.string());
    if (it == m_faces.end()) {
      FT_Face face = nullptr;
      if (FT_New_Face(m_library, path.c_str(), 0, &face) != 0)
        throw RenderError("cannot load font " + path.string() + " (not a readable TrueType/OpenType file)");
      it = m_faces.emplace(path.string(), face).first;
    }
    FT_Set_Pixel_Sizes(it->second, 0, static_cast<FT_UInt>(std::max(1, pixelHeight)));
    return it->second;
  }

 private:
  FT_Library m_library = nullptr;
  std::map<std::string, FT_Face> m_faces;
};

FontCache& Fonts() {
  thread_local FontCache cache;
  return cache;
}

void Blend(Image& image, int x, int y, Rgba color, double coverage) {
  if (x < 0 || y < 0 || x >= image.width || y >= image.height || coverage <= 0.0) return;
  const double a = coverage * color.a / 255.0;
  const std::size_t i =
      (static_cast<std::size_t>(y) * static_cast<std::size_t>(image.width) + static_cast<std::size_t>(x)) * 4;
  auto mix = [a](std::uint8_t dst, std::uint8_t src) {
    return static_cast<std::uint8_t>(std::lround(src * a + dst * (1.0 - a)));
  };
  image.pixels[i] = mix(image.pixels[i], color.r);
  image.pixels[i + 1] = mix(image.pixels[i + 1], color.g);
  image.pixels[i + 2] = mix(image.pixels[i + 2], color.b);
  image.pixels[i + 3] = static_cast<std::uint8_t>(std::lround(255.0 * a + image.pixels[i + 3] * (1.0 - a)));
}

}  // namespace

int TextWidth(int pixel_height, std::string_view text, const std::filesystem::path& font_path) {
  FT_Face face = Fonts().Face(font_path, pixel_height);
  long advance = 0;
  for (const char ch : text) {
    if (FT_Load_Char(face, static_cast<unsigned char>(ch), FT_LOAD_DEFAULT) != 0) continue;
    advance += face->glyph->advance.x;
  }
  return static_cast<int>(advance >> 6);
}

void DrawText(Image& image, int x, int y, int pixel_height, std::string_view text, Rgba color,
              const std::filesystem::path& font_path) {
  FT_Face face = Fonts().Face(font_path, pixel_height);
  const long baseline = y + (face->size->metrics.ascender >> 6);
  long penX = static_cast<long>(x) << 6;
  for (const char ch : text) {
    if (FT_Load_Char(face, static_cast<unsigned char>(ch), FT_LOAD_RENDER) != 0) continue;
    const FT_GlyphSlot glyph = face->glyph;
    const FT_Bitmap& bitmap = glyph->bitmap;
    const long left = (penX >> 6) + glyph->bitmap_left;
    const long top = baseline - glyph->bitmap_top;
    for (unsigned row = 0; row < bitmap.rows; ++row) {
      for (unsigned col = 0; col < bitmap.width; ++col) {
        const std::uint8_t value = bitmap.buffer[row * static_cast<unsigned>(bitmap.pitch) + col];
        Blend(image, static_cast<int>(left + col), static_cast<int>(top + row), color, value / 255.0);
      }
    }
    penX += glyph->advance.x;
  }
}

namespace detail {

/// The round number in the top-left corner of the room and each beacon's name beside it.
void DrawSceneText(Image& image, const Scene& scene, const FrameStyle& style, const Layout& layout) {
  const Palette& palette = style.palette;
  if (style.show_round) {
    const int height = std::max(12, static_cast<int>(std::lround(0.03 * layout.side)));
    const std::string label = "round " + std::to_string(scene.round);
    const int x = static_cast<int>(layout.originX) + height / 3;
    const int y = static_cast<int>(layout.originY) + height / 4;
    const int width = TextWidth(height, label, style.font_path);
    // A translucent backing keeps the number readable when robots pass underneath.
    const Rgba backing{palette.background.r, palette.background.g, palette.background.b, 190};
    for (int py = y - 1; py < y + height + height / 4; ++py)
      for (int px = x - 2; px < x + width + 3; ++px) Blend(image, px, py, backing, 1.0);
    DrawText(image, x, y, height, label, palette.text, style.font_path);
  }
  const int beaconHeight = std::max(10, static_cast<int>(std::lround(0.022 * layout.side)));
  const double radius = scene.robot_diameter / 2.0 * layout.scale;
  for (const SceneBeacon& beacon : scene.beacons) {
    if (beacon.name.empty()) continue;
    const Point c = layout.ToPixel(beacon.x, beacon.y);
    const double h = std::max(4.0, radius * 0.8);
    DrawText(image, static_cast<int>(c.x + h + 2.0), static_cast<int>(c.y - h - beaconHeight), beaconHeight,
             beacon.name, palette.beacon, style.font_path);
  }
}

}  // namespace detail
}  // namespace bristle::render
