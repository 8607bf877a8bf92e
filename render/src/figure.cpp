// SPDX-License-Identifier: MIT
// Figures like the paper's Figs. 1-4: chosen rounds as labelled panels in a row or grid.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "bristle/render/render.h"

namespace bristle::render {

Image ComposeFigure(std::span<const Image> panels, const FigureOptions& options) {
  if (panels.empty()) throw RenderError("figure: no panels to compose");
  const int pw = panels[0].width;
  const int ph = panels[0].height;
  for (const Image& panel : panels)
    if (panel.width != pw || panel.height != ph) throw RenderError("figure: panels differ in size");
  if (options.columns < 0 || options.gap < 0) throw RenderError("figure: columns and gap must be >= 0");
  const int count = static_cast<int>(panels.size());
  const int columns = options.columns == 0 ? count : std::min(options.columns, count);
  const int rows = (count + columns - 1) / columns;
  const int labelHeight =
      options.label_height > 0 ? options.label_height : std::max(12, static_cast<int>(std::lround(0.04 * ph)));
  const int strip = options.labels ? labelHeight + labelHeight / 2 : 0;
  const int gap = options.gap;
  Image figure = Image::Filled(gap + columns * (pw + gap), gap + rows * (ph + strip + gap), options.background);

  for (int i = 0; i < count; ++i) {
    const int x0 = gap + (i % columns) * (pw + gap);
    const int y0 = gap + (i / columns) * (ph + strip + gap);
    const Image& panel = panels[static_cast<std::size_t>(i)];
    for (int y = 0; y < ph; ++y) {
      std::memcpy(figure.pixels.data() + (static_cast<std::size_t>(y0 + y) * static_cast<std::size_t>(figure.width) +
                                          static_cast<std::size_t>(x0)) * 4,
                  panel.pixels.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(pw) * 4,
                  static_cast<std::size_t>(pw) * 4);
    }
    if (!options.labels) continue;
    std::string label = "(";
    label += static_cast<char>('a' + i % 26);
    label += ")";
    if (static_cast<std::size_t>(i) < options.captions.size() && !options.captions[static_cast<std::size_t>(i)].empty())
      label += " " + options.captions[static_cast<std::size_t>(i)];
    const int width = TextWidth(labelHeight, label, options.font_path);
    DrawText(figure, x0 + (pw - width) / 2, y0 + ph + labelHeight / 4, labelHeight, label, options.text,
             options.font_path);
  }
  return figure;
}

FigureRecorder::FigureRecorder(std::vector<std::int64_t> rounds, bool capture_end, int trail_length, bool contacts)
    : m_rounds(std::move(rounds)), m_captureEnd(capture_end), m_contacts(contacts), m_trails(trail_length) {
  std::sort(m_rounds.begin(), m_rounds.end());
}

void FigureRecorder::OnStart(const World& world) {
  m_trails.Record(world.Robots());
  if (std::binary_search(m_rounds.begin(), m_rounds.end(), world.Round())) Keep(world);
}

void FigureRecorder::OnRound(const World& world) {
  m_trails.Record(world.Robots());
  if (std::binary_search(m_rounds.begin(), m_rounds.end(), world.Round())) Keep(world);
}

void FigureRecorder::OnFinish(const World& world) {
  if (m_captureEnd) Keep(world);
}

void FigureRecorder::Capture(const World& world) { Keep(world); }

void FigureRecorder::Keep(const World& world) {
  const std::int64_t round = world.Round();
  const auto same = std::find_if(m_scenes.begin(), m_scenes.end(), [&](const Scene& s) { return s.round == round; });
  if (same != m_scenes.end()) return;
  Scene scene = SceneFromWorld(world, &m_trails, m_contacts);
  const auto at = std::upper_bound(m_scenes.begin(), m_scenes.end(), round,
                                   [](std::int64_t r, const Scene& s) { return r < s.round; });
  m_scenes.insert(at, std::move(scene));
}

Image FigureRecorder::Compose(const FrameStyle& style, FigureOptions options) const {
  if (m_scenes.empty()) throw RenderError("figure: no rounds were captured (the run ended before any asked-for round?)");
  Renderer renderer;
  std::vector<Image> panels;
  panels.reserve(m_scenes.size());
  for (const Scene& scene : m_scenes) panels.push_back(renderer.Render(scene, style));
  if (options.captions.empty())
    for (const Scene& scene : m_scenes) options.captions.push_back("round " + std::to_string(scene.round));
  return ComposeFigure(panels, options);
}

}  // namespace bristle::render
