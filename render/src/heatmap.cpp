// SPDX-License-Identifier: MIT
#include "bristle/render/heatmap.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "layout.h"

namespace bristle::render {
namespace {

// The ramps' middle colours (their ends: white and the style's hot colour).
constexpr Rgba kRobotMiddle{250, 160, 50, 255};
constexpr Rgba kWallMiddle{110, 175, 240, 255};
constexpr Rgba kObstacleMiddle{150, 215, 140, 255};

// Colour of a ramp from white (t = 0) through `middle` (t = 0.5) to `hot` (t = 1).
Rgba Ramp(double t, Rgba middle, Rgba hot) {
  const auto mix = [](double a, double b, double f) { return a + (b - a) * f; };
  const Rgba white{255, 255, 255, 255};
  const Rgba& from = t < 0.5 ? white : middle;
  const Rgba& to = t < 0.5 ? middle : hot;
  const double f = t < 0.5 ? t * 2.0 : (t - 0.5) * 2.0;
  return Rgba{static_cast<std::uint8_t>(std::lround(mix(from.r, to.r, f))),
              static_cast<std::uint8_t>(std::lround(mix(from.g, to.g, f))),
              static_cast<std::uint8_t>(std::lround(mix(from.b, to.b, f))), 255};
}

// Each contact adds a smooth bump of height 1 that is exactly zero beyond `radius` pixels, so a
// pixel far from every contact keeps the background colour.
void Splat(std::vector<float>& density, int width, int height, Point centre, double radius) {
  const int x0 = std::max(0, static_cast<int>(std::floor(centre.x - radius)));
  const int x1 = std::min(width - 1, static_cast<int>(std::ceil(centre.x + radius)));
  const int y0 = std::max(0, static_cast<int>(std::floor(centre.y - radius)));
  const int y1 = std::min(height - 1, static_cast<int>(std::ceil(centre.y + radius)));
  const double r2 = radius * radius;
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const double dx = x + 0.5 - centre.x;
      const double dy = y + 0.5 - centre.y;
      const double d2 = dx * dx + dy * dy;
      if (d2 >= r2) continue;
      const double fall = 1.0 - d2 / r2;
      density[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)] +=
          static_cast<float>(fall * fall);
    }
  }
}

// Ramp position of each density: 0 where nothing touched, else 0.15 .. 1 on a log scale up to the densest pixel,
// so one stray contact shows and a crowded spot does not wash out the rest.
std::vector<double> RampPositions(const std::vector<float>& density) {
  const float peak = density.empty() ? 0.0F : *std::max_element(density.begin(), density.end());
  std::vector<double> t(density.size(), 0.0);
  if (peak <= 0.0F) return t;
  const double scale = std::log1p(static_cast<double>(peak));
  for (std::size_t i = 0; i < density.size(); ++i) {
    if (density[i] > 0.0F) t[i] = 0.15 + 0.85 * std::log1p(static_cast<double>(density[i])) / scale;
  }
  return t;
}

void FillRect(Image& image, double x0, double y0, double x1, double y1, Rgba color) {
  const int ix0 = std::clamp(static_cast<int>(std::floor(x0)), 0, image.width);
  const int ix1 = std::clamp(static_cast<int>(std::ceil(x1)), 0, image.width);
  const int iy0 = std::clamp(static_cast<int>(std::floor(y0)), 0, image.height);
  const int iy1 = std::clamp(static_cast<int>(std::ceil(y1)), 0, image.height);
  for (int y = iy0; y < iy1; ++y) {
    for (int x = ix0; x < ix1; ++x) image.Set(x, y, color);
  }
}

// Pixels within width / 2 of the segment a-b.
void DrawSegment(Image& image, Point a, Point b, double width, Rgba color) {
  const double half = width / 2.0;
  const int x0 = std::max(0, static_cast<int>(std::floor(std::min(a.x, b.x) - half)));
  const int x1 = std::min(image.width - 1, static_cast<int>(std::ceil(std::max(a.x, b.x) + half)));
  const int y0 = std::max(0, static_cast<int>(std::floor(std::min(a.y, b.y) - half)));
  const int y1 = std::min(image.height - 1, static_cast<int>(std::ceil(std::max(a.y, b.y) + half)));
  const double vx = b.x - a.x;
  const double vy = b.y - a.y;
  const double length2 = vx * vx + vy * vy;
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const double px = x + 0.5 - a.x;
      const double py = y + 0.5 - a.y;
      const double f = length2 > 0.0 ? std::clamp((px * vx + py * vy) / length2, 0.0, 1.0) : 0.0;
      const double dx = px - f * vx;
      const double dy = py - f * vy;
      if (dx * dx + dy * dy <= half * half) image.Set(x, y, color);
    }
  }
}

// Pixels whose centre lies inside the convex polygon `corners` (either winding).
void FillConvex(Image& image, const std::vector<Point>& corners, Rgba color) {
  if (corners.size() < 3) return;
  double lo_x = corners[0].x, hi_x = corners[0].x, lo_y = corners[0].y, hi_y = corners[0].y;
  for (const Point& p : corners) {
    lo_x = std::min(lo_x, p.x);
    hi_x = std::max(hi_x, p.x);
    lo_y = std::min(lo_y, p.y);
    hi_y = std::max(hi_y, p.y);
  }
  const int x0 = std::max(0, static_cast<int>(std::floor(lo_x)));
  const int x1 = std::min(image.width - 1, static_cast<int>(std::ceil(hi_x)));
  const int y0 = std::max(0, static_cast<int>(std::floor(lo_y)));
  const int y1 = std::min(image.height - 1, static_cast<int>(std::ceil(hi_y)));
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const double px = x + 0.5;
      const double py = y + 0.5;
      bool positive = false;
      bool negative = false;
      for (std::size_t i = 0; i < corners.size(); ++i) {
        const Point& a = corners[i];
        const Point& b = corners[(i + 1) % corners.size()];
        const double cross = (b.x - a.x) * (py - a.y) - (b.y - a.y) * (px - a.x);
        positive = positive || cross > 0.0;
        negative = negative || cross < 0.0;
      }
      if (!(positive && negative)) image.Set(x, y, color);
    }
  }
}

// Pixels whose centre is at distance [inner, outer) from c (inner 0: a disc).
void FillRing(Image& image, Point c, double inner, double outer, Rgba color) {
  const int x0 = std::max(0, static_cast<int>(std::floor(c.x - outer)));
  const int x1 = std::min(image.width - 1, static_cast<int>(std::ceil(c.x + outer)));
  const int y0 = std::max(0, static_cast<int>(std::floor(c.y - outer)));
  const int y1 = std::min(image.height - 1, static_cast<int>(std::ceil(c.y + outer)));
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const double d2 = (x + 0.5 - c.x) * (x + 0.5 - c.x) + (y + 0.5 - c.y) * (y + 0.5 - c.y);
      if (d2 >= inner * inner && d2 < outer * outer) image.Set(x, y, color);
    }
  }
}

}  // namespace

Image ContactHeatMap(double room_size, std::span<const ContactEvent> contacts,
                     std::span<const std::vector<Point>> leader_path, const HeatMapStyle& style) {
  WorldDef def;
  def.room_size = room_size;
  return ContactHeatMap(def, contacts, leader_path, style);
}

Image ContactHeatMap(const WorldDef& def, std::span<const ContactEvent> contacts,
                     std::span<const std::vector<Point>> leader_path, const HeatMapStyle& style, HeatMapScale* scale) {
  const double room_size = def.room_size;
  const bool circular = def.room_shape == RoomShape::Circle;
  if (style.width < 16 || style.width > 8192 || style.height < 16 || style.height > 8192) {
    throw RenderError("contact heat map: size " + std::to_string(style.width) + "x" + std::to_string(style.height) +
                      " is outside 16 .. 8192 pixels a side");
  }
  Scene scene;
  scene.room_size = room_size;
  FrameStyle frame;
  frame.width = style.width;
  frame.height = style.height;
  const detail::Layout layout = detail::MakeLayout(scene, frame);

  const std::size_t pixels = static_cast<std::size_t>(style.width) * static_cast<std::size_t>(style.height);
  std::vector<float> robot(pixels, 0.0F);
  std::vector<float> wall(pixels, 0.0F);
  const bool any_obstacle = std::any_of(contacts.begin(), contacts.end(),
                                        [](const ContactEvent& event) { return event.kind == ContactKind::Obstacle; });
  std::vector<float> obstacle(any_obstacle ? pixels : 0, 0.0F);
  const double radius = std::max(1.0, style.spread * layout.scale);
  for (const ContactEvent& event : contacts) {
    std::vector<float>& density =
        event.kind == ContactKind::Robot ? robot : (event.kind == ContactKind::Obstacle ? obstacle : wall);
    Splat(density, style.width, style.height, layout.ToPixel(event.x, event.y), radius);
  }
  if (scale != nullptr) {
    // A smudge of height 1 at its centre holds pi R^2 / 3 pixels^2 of density: one contact; a unit of area is
    // layout.scale^2 pixels.
    const double per_density = 3.0 * layout.scale * layout.scale / (std::numbers::pi * radius * radius);
    const auto range = [per_density](const std::vector<float>& density) {
      HeatMapRange out;
      const float peak = density.empty() ? 0.0F : *std::max_element(density.begin(), density.end());
      out.any = peak > 0.0F;
      out.single = per_density;
      out.peak = static_cast<double>(peak) * per_density;
      return out;
    };
    *scale = HeatMapScale{range(robot), range(wall), range(obstacle)};
  }
  const std::vector<double> robot_t = RampPositions(robot);
  const std::vector<double> wall_t = RampPositions(wall);
  const std::vector<double> obstacle_t = RampPositions(obstacle);
  // The round arena's centre and radius (pixels): heat only inside it.
  const Point centre = layout.ToPixel(room_size / 2.0, room_size / 2.0);
  const double arena = layout.side / 2.0;

  // The two ramps multiply: alone each shows its own colour, where both are dense the spot darkens.
  Image image = Image::Filled(style.width, style.height, style.background);
  const Rgba robot_middle = kRobotMiddle;
  const Rgba wall_middle = kWallMiddle;
  const Rgba obstacle_middle = kObstacleMiddle;
  const double left = layout.originX;
  const double top = layout.originY;
  for (int y = std::max(0, static_cast<int>(std::floor(top)));
       y < std::min(style.height, static_cast<int>(std::ceil(top + layout.side))); ++y) {
    for (int x = std::max(0, static_cast<int>(std::floor(left)));
         x < std::min(style.width, static_cast<int>(std::ceil(left + layout.side))); ++x) {
      const std::size_t i =
          static_cast<std::size_t>(y) * static_cast<std::size_t>(style.width) + static_cast<std::size_t>(x);
      const double o_t = any_obstacle ? obstacle_t[i] : 0.0;
      if (robot_t[i] == 0.0 && wall_t[i] == 0.0 && o_t == 0.0) continue;
      if (circular) {
        const double dx = x + 0.5 - centre.x;
        const double dy = y + 0.5 - centre.y;
        if (dx * dx + dy * dy >= arena * arena) continue;
      }
      const Rgba r = Ramp(robot_t[i], robot_middle, style.robot_hot);
      const Rgba w = Ramp(wall_t[i], wall_middle, style.wall_hot);
      const auto channel = [](int bg, int a, int b) { return static_cast<std::uint8_t>(bg * a * b / (255 * 255)); };
      Rgba mixed{channel(style.background.r, r.r, w.r), channel(style.background.g, r.g, w.g),
                 channel(style.background.b, r.b, w.b), 255};
      if (o_t > 0.0) {
        const Rgba o = Ramp(o_t, obstacle_middle, style.obstacle_hot);
        mixed = Rgba{channel(mixed.r, o.r, 255), channel(mixed.g, o.g, 255), channel(mixed.b, o.b, 255), 255};
      }
      image.Set(x, y, mixed);
    }
  }

  // Walls just outside the room, as in the frames: the square's four, or the round arena's ring.
  const double right = left + layout.side;
  const double bottom = top + layout.side;
  const double t = layout.wall;
  if (circular) {
    FillRing(image, centre, arena, arena + t, style.wall);
  } else {
    FillRect(image, left - t, top - t, right + t, top, style.wall);
    FillRect(image, left - t, bottom, right + t, bottom + t, style.wall);
    FillRect(image, left - t, top, left, bottom, style.wall);
    FillRect(image, right, top, right + t, bottom, style.wall);
  }

  // Obstacles over the heat (robots touch them from outside, so the half of a smudge inside is hidden), as in the
  // frames: filled shapes, and each wall polyline as wide as the room's walls.
  for (const ObstacleDef& shape : def.obstacles) {
    if (shape.shape == ObstacleShape::Circle) {
      FillRing(image, layout.ToPixel(shape.x, shape.y), 0.0, shape.radius * layout.scale, style.obstacle);
      continue;
    }
    const auto outline = ObstacleOutline(shape);
    if (shape.shape == ObstacleShape::Wall) {
      for (std::size_t k = 1; k < outline.size(); ++k) {
        if (const auto inside = detail::ClipToRoom(outline[k - 1], outline[k], layout.roomSize)) {
          DrawSegment(image, layout.ToPixel((*inside)[0][0], (*inside)[0][1]),
                      layout.ToPixel((*inside)[1][0], (*inside)[1][1]), t, style.obstacle);
        }
      }
    } else {
      std::vector<Point> corners;
      for (const auto& point : detail::ClipToRoom(outline, layout.roomSize))
        corners.push_back(layout.ToPixel(point[0], point[1]));
      if (corners.size() >= 3) FillConvex(image, corners, style.obstacle);
    }
  }

  for (const std::vector<Point>& stretch : leader_path) {
    for (std::size_t k = 1; k < stretch.size(); ++k) {
      DrawSegment(image, layout.ToPixel(stretch[k - 1].x, stretch[k - 1].y), layout.ToPixel(stretch[k].x, stretch[k].y),
                  style.path_width, style.path);
    }
  }
  // A dot where the leader ended, so the path's direction reads at a glance.
  if (!leader_path.empty() && !leader_path.back().empty()) {
    const Point end = layout.ToPixel(leader_path.back().back().x, leader_path.back().back().y);
    DrawSegment(image, end, end, std::max(7.0, 3.5 * style.path_width), style.path);
  }
  return image;
}

namespace {

// "3,412" for counts, "61" or "0.5" for smaller values.
std::string AreaText(double value) {
  if (value >= 1000.0) {
    const std::string digits = std::to_string(std::llround(value));
    std::string grouped;
    for (std::size_t i = 0; i < digits.size(); ++i) {
      if (i > 0 && (digits.size() - i) % 3 == 0) grouped.push_back(',');
      grouped.push_back(digits[i]);
    }
    return grouped;
  }
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", value);
  return text;
}

// One row of the scale: the ramp's name, its gradient from white to the darkest shade with a tick at one contact's
// smudge, and the densest pixel's value at the right end.
void DrawScaleRow(Image& image, int top, int row_height, const std::string& name, const HeatMapRange& range,
                  Rgba middle, Rgba hot, const HeatMapStyle& style) {
  const int text_height = std::max(8, row_height * 11 / 20);
  const int text_top = top + (row_height - text_height) / 2;
  const int left = std::max(4, style.width / 50);
  const int label_width = TextWidth(text_height, "robot-obstacle", style.font_path) + left;
  const std::string peak = range.any ? AreaText(range.peak) : std::string("none");
  const int peak_width = TextWidth(text_height, "0,000,000", style.font_path) + left;
  const int bar_left = left + label_width;
  const int bar_right = style.width - left - peak_width;
  DrawText(image, left, text_top, text_height, name, style.text, style.font_path);
  DrawText(image, bar_right + left / 2, text_top, text_height, peak, style.text, style.font_path);
  if (bar_right <= bar_left + 4) return;
  const int bar_top = top + row_height / 4;
  const int bar_bottom = top + row_height - row_height / 4;
  const double log_peak = std::log1p(range.any ? range.peak / range.single : 1.0);
  for (int x = bar_left; x < bar_right; ++x) {
    // Left end: white (no contact); then the map's ramp positions 0.15 .. 1 for densities up to the peak.
    const double f = static_cast<double>(x - bar_left) / std::max(1, bar_right - bar_left - 1);
    const Rgba color = range.any && f > 0.0 ? Ramp(0.15 + 0.85 * f, middle, hot) : style.background;
    for (int y = bar_top; y < bar_bottom; ++y) image.Set(x, y, color);
  }
  // A frame just outside the gradient, so that its ends keep their colours.
  for (int x = bar_left - 1; x <= bar_right; ++x) {
    image.Set(x, bar_top - 1, style.text);
    image.Set(x, bar_bottom, style.text);
  }
  for (int y = bar_top - 1; y <= bar_bottom; ++y) {
    image.Set(bar_left - 1, y, style.text);
    image.Set(bar_right, y, style.text);
  }
  if (!range.any) return;
  // The tick at one contact's smudge centre (density 1): ramp position 0.15 + 0.85 log(2) / log(1 + peak density).
  const double f = std::min(1.0, std::log(2.0) / log_peak);
  const int tick = bar_left + static_cast<int>(std::lround(f * (bar_right - bar_left - 1)));
  for (int y = bar_bottom; y < std::min(image.height, bar_bottom + row_height / 5 + 2); ++y)
    image.Set(tick, y, style.text);
}

int ScaleRowHeight(int image_height) { return std::clamp(image_height / 30, 12, 40); }

}  // namespace

int HeatMapScaleHeight(int image_height, bool obstacle_row) {
  const int row = ScaleRowHeight(image_height);
  // A caption row, a row per ramp and half a row of margin at the bottom.
  return row + (obstacle_row ? 3 : 2) * row + row / 2;
}

Image ContactHeatMapWithScale(const WorldDef& def, std::span<const ContactEvent> contacts,
                              std::span<const std::vector<Point>> leader_path, const HeatMapStyle& style) {
  const bool any_obstacle = std::any_of(contacts.begin(), contacts.end(),
                                        [](const ContactEvent& event) { return event.kind == ContactKind::Obstacle; });
  const int row_height = ScaleRowHeight(style.height);
  const int caption_height = row_height;
  HeatMapStyle map_style = style;
  map_style.height = style.height - HeatMapScaleHeight(style.height, any_obstacle);
  if (map_style.height < 16 || map_style.width < 16) {
    throw RenderError("contact heat map: " + std::to_string(style.width) + "x" + std::to_string(style.height) +
                      " pixels leave no room for the map above its colour scale");
  }
  HeatMapScale scale;
  const Image map = ContactHeatMap(def, contacts, leader_path, map_style, &scale);
  Image image = Image::Filled(style.width, style.height, style.background);
  std::copy(map.pixels.begin(), map.pixels.end(), image.pixels.begin());
  int top = map_style.height;
  const int text_height = std::max(8, row_height * 11 / 20);
  const std::string caption =
      "contacts per unit area (log scale; tick: one contact, " + AreaText(scale.robot.single) + " per unit area)";
  DrawText(image, std::max(4, style.width / 50), top + (caption_height - text_height) / 2, text_height, caption,
           style.text, style.font_path);
  top += caption_height;
  DrawScaleRow(image, top, row_height, "robot-robot", scale.robot, kRobotMiddle, style.robot_hot, style);
  top += row_height;
  DrawScaleRow(image, top, row_height, "robot-wall", scale.wall, kWallMiddle, style.wall_hot, style);
  top += row_height;
  if (any_obstacle) {
    DrawScaleRow(image, top, row_height, "robot-obstacle", scale.obstacle, kObstacleMiddle, style.obstacle_hot, style);
  }
  return image;
}

}  // namespace bristle::render
