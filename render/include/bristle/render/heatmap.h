// SPDX-License-Identifier: MIT
// contacts.png: where a run's contacts happened, as a heat map over the room, drawn on the CPU.
#pragma once

#include <filesystem>
#include <span>
#include <vector>

#include "bristle/engine/contacts.h"
#include "bristle/render/render.h"

namespace bristle::render {

/// How a contact heat map looks.
struct HeatMapStyle {
  int width = 800;                      ///< image width (pixels, 16 .. 8192)
  int height = 800;                     ///< image height (pixels, 16 .. 8192)
  Rgba background{255, 255, 255, 255};  ///< floor with no contacts, and the margin
  Rgba wall{60, 60, 60, 255};           ///< the four walls
  Rgba robot_hot{170, 20, 10, 255};     ///< robot-robot ramp at the densest spot (white .. orange .. this)
  Rgba wall_hot{10, 40, 150, 255};      ///< robot-wall ramp at the densest spot (white .. light blue .. this)
  Rgba obstacle_hot{20, 110, 40, 255};  ///< robot-obstacle ramp at the densest spot (white .. light green .. this)
  Rgba obstacle{100, 110, 125, 255};    ///< the obstacles, drawn over the heat (the frames' palette.obstacle)
  Rgba path{0, 0, 0, 255};              ///< the leader's path
  double spread = 0.125;                ///< radius of each contact's smudge (room units; half a robot diameter)
  double path_width = 2.0;              ///< leader path line width (pixels)
  Rgba text{40, 40, 40, 255};           ///< the colour scale's labels and tick marks
  std::filesystem::path font_path;      ///< font of the colour scale (empty = DejaVu Sans)
};

/// What one kind's ramp means: contacts per unit area (room units^-2) of the darkest shade, and of the centre of
/// a single contact's smudge (the shades between are on a log scale from 0).
struct HeatMapRange {
  bool any = false;     ///< contacts of this kind were drawn
  double single = 0.0;  ///< one contact's smudge at its centre (contacts per unit area)
  double peak = 0.0;    ///< the densest pixel, the ramp's darkest shade (contacts per unit area)
};

/// What a heat map's colours mean, per contact kind.
struct HeatMapScale {
  HeatMapRange robot;     ///< robot-robot ramp
  HeatMapRange wall;      ///< robot-wall ramp
  HeatMapRange obstacle;  ///< robot-obstacle ramp
};

/// The heat map of `contacts` in a room of side `room_size`: robot-robot and robot-wall contact points
/// (ContactEvent::x, y) each in their own ramp, brighter to darker on a log scale of density, with the
/// leader's path drawn over them (one polyline per stretch; none when `leader_path` is empty).
Image ContactHeatMap(double room_size, std::span<const ContactEvent> contacts,
                     std::span<const std::vector<Point>> leader_path, const HeatMapStyle& style = {});

/// As above over the room of `def`: its side, its wall's shape (the round arena's ring, with heat only inside it)
/// and its obstacles, drawn in `style.obstacle` over the heat. Robot-obstacle contacts have a ramp of their own
/// (white .. light green .. `style.obstacle_hot`), multiplied with the other two as they are with each other.
/// A square room without obstacles gives the image the room_size form gives, bit for bit. `scale`, when given,
/// receives what each ramp's shades mean.
Image ContactHeatMap(const WorldDef& def, std::span<const ContactEvent> contacts,
                     std::span<const std::vector<Point>> leader_path, const HeatMapStyle& style = {},
                     HeatMapScale* scale = nullptr);

/// Height (pixels) of the colour scale ContactHeatMapWithScale puts under a map in an image `image_height` pixels
/// tall, with or without the robot-obstacle row; the map itself is `image_height` minus this, laid out as usual.
int HeatMapScaleHeight(int image_height, bool obstacle_row);

/// contacts.png: the heat map over the room of `def` with a colour scale under it, `style.width` x `style.height`
/// in all. The scale has a row per ramp (robot-robot, robot-wall, and robot-obstacle when there were any), each from
/// white to its darkest shade, marked in contacts per unit area at one contact's smudge and at the densest pixel, so
/// that two maps can be compared although each ramp ends at its own peak. Needs a font (DejaVu Sans by default).
Image ContactHeatMapWithScale(const WorldDef& def, std::span<const ContactEvent> contacts,
                              std::span<const std::vector<Point>> leader_path, const HeatMapStyle& style = {});

}  // namespace bristle::render
