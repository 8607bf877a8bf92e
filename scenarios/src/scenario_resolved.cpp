// SPDX-License-Identifier: MIT
// The resolved scenario: every key with the value it got, as TOML (`bristle validate`) and JSON (summary.json).
#include "bristle/scenarios/scenario.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <sstream>

#include <nlohmann/json.hpp>

#include "scenario_internal.h"

namespace bristle {
namespace {

toml::array ParamArray(const ParamTable& table) {
  toml::array rows;
  for (const auto& row : table) {
    toml::array cells;
    for (const double cell : row) cells.push_back(cell);
    rows.push_back(std::move(cells));
  }
  return rows;
}

std::string NoiseName(NoiseKind kind) {
  switch (kind) {
    case NoiseKind::Gaussian:
      return "gaussian";
    case NoiseKind::LogNormal:
      return "lognormal";
    case NoiseKind::Outlier:
      return "outlier";
  }
  return "gaussian";
}

toml::array UidArray(const std::vector<Uid>& uids) {
  toml::array out;
  for (const Uid uid : uids) out.push_back(static_cast<std::int64_t>(uid));
  return out;
}

toml::table ResolvedTable(const Scenario& s) {
  const WorldDef& w = s.world;
  toml::table params;
  // Not a structured binding: clang before 16 (clang-tidy 14) cannot capture one in a lambda.
  for (const auto& entry : s.params.Values()) {
    const auto& name = entry.first;
    std::visit(
        [&](const auto& typed) {
          using T = std::decay_t<decltype(typed)>;
          if constexpr (std::is_same_v<T, ParamTable>) {
            params.insert(name, ParamArray(typed));
          } else {
            params.insert(name, typed);
          }
        },
        entry.second);
  }
  toml::array panels;
  for (const PanelSpec& panel : s.render.panels) {
    if (panel.kind == PanelSpec::Kind::Round) {
      panels.push_back(panel.round);
    } else {
      panels.push_back(PanelText(panel));
    }
  }
  toml::table palette;
  for (const auto& [name, colour] : s.render.palette) palette.insert(name, colour);
  const BeaconDef* field = nullptr;
  for (const BeaconDef& beacon : w.beacons) {
    if (beacon.name == "P") field = &beacon;
  }
  toml::table field_table{{"enabled", field != nullptr}};
  if (field != nullptr) {
    field_table.insert("x", field->x);
    field_table.insert("y", field->y);
    field_table.insert("radius", field->ring_radius);
    field_table.insert("band", field->ring_band);
  }
  toml::table placement{{"seed", static_cast<std::int64_t>(s.placement_seed)}};
  if (!s.poses.empty()) {
    toml::array robots;
    for (const Pose& pose : s.poses) {
      robots.push_back(toml::table{{"x", pose.x}, {"y", pose.y}, {"heading_deg", pose.heading * kDegreesPerRadian}});
    }
    placement.insert("robots", std::move(robots));
  }
  return toml::table{
      {"name", s.name},
      {"description", s.description},
      {"robots", s.robots},
      {"rounds", s.rounds},
      {"seed", static_cast<std::int64_t>(w.seed)},
      {"threads", w.threads},
      {"behavior", toml::table{{"name", s.behavior}, {"params", std::move(params)}}},
      {"room", toml::table{{"size", w.room_size}}},
      {"robot", toml::table{{"diameter", w.robot.diameter},
                            {"max_step", w.robot.max_step},
                            {"max_turn_deg", w.robot.max_turn * kDegreesPerRadian}}},
      {"sensing", toml::table{{"noise", NoiseName(w.sensing.noise)},
                              {"sigma", w.sensing.sigma},
                              {"range", w.sensing.range},
                              {"outlier_fraction", w.sensing.outlier_fraction},
                              {"outlier_max", w.sensing.outlier_max},
                              {"bits", w.sensing.bits},
                              {"period", w.sensing.period},
                              {"max_neighbors", w.sensing.max_neighbors},
                              {"dropout", w.sensing.dropout}}},
      {"radio", toml::table{{"range", w.radio.range},
                            {"max_bytes", static_cast<std::int64_t>(w.radio.max_bytes)},
                            {"loss", w.radio.loss}}},
      {"faults", toml::table{{"dead_sensors", UidArray(w.faults.dead_sensors)},
                             {"dead_sensor_round", w.faults.dead_sensor_round},
                             {"dead_radios", UidArray(w.faults.dead_radios)},
                             {"dead_radio_round", w.faults.dead_radio_round},
                             {"stuck", UidArray(w.faults.stuck)},
                             {"stuck_round", w.faults.stuck_round},
                             {"speed_bias", w.faults.speed_bias},
                             {"turn_bias_deg", w.faults.turn_bias * kDegreesPerRadian},
                             {"speed_noise", w.faults.speed_noise},
                             {"turn_noise_deg", w.faults.turn_noise * kDegreesPerRadian}}},
      {"physics", toml::table{{"substeps", w.physics.substeps},
                              {"velocity_iterations", w.physics.velocity_iterations},
                              {"position_iterations", w.physics.position_iterations},
                              {"drive_force", w.physics.drive_force},
                              {"drive_torque", w.physics.drive_torque},
                              {"ground_friction", w.physics.ground_friction},
                              {"contact_friction", w.physics.contact_friction},
                              {"no_reverse", w.physics.no_reverse}}},
      {"placement", std::move(placement)},
      {"field", std::move(field_table)},
      {"render", toml::table{{"width", s.render.width},
                             {"height", s.render.height},
                             {"every", s.render.every},
                             {"trail", s.render.trail},
                             {"fps", s.render.fps},
                             {"panels", std::move(panels)},
                             {"background", s.render.background},
                             {"antialias", s.render.antialias},
                             {"contact_rings", s.render.contact_rings},
                             {"palette", std::move(palette)}}},
      {"output", toml::table{{"dir", s.output.dir},
                             {"trace", s.output.trace},
                             {"contacts", s.output.contacts},
                             {"frames", s.output.frames},
                             {"figure", s.output.figure},
                             {"video", s.output.video}}},
  };
}

}  // namespace

std::string ResolvedToml(const Scenario& scenario) {
  // toml++'s writer, without indentation; floats in their shortest round-trip digits (TOML_FLOAT_CHARCONV).
  std::ostringstream out;
  out << toml::toml_formatter{ResolvedTable(scenario), toml::format_flags::allow_unicode_strings};
  out << '\n';
  return out.str();
}

namespace {

nlohmann::json JsonOf(const toml::node& node) {
  if (const auto* v = node.as_string()) return v->get();
  if (const auto* v = node.as_integer()) return v->get();
  if (const auto* v = node.as_floating_point()) return v->get();
  if (const auto* v = node.as_boolean()) return v->get();
  nlohmann::json out = node.is_array() ? nlohmann::json::array() : nlohmann::json::object();
  if (const auto* array = node.as_array()) {
    for (const toml::node& item : *array) out.push_back(JsonOf(item));
  } else if (const auto* table = node.as_table()) {
    for (auto&& [key, value] : *table) out[std::string(key.str())] = JsonOf(value);
  }
  return out;
}

}  // namespace

nlohmann::json ResolvedJson(const Scenario& scenario) { return JsonOf(ResolvedTable(scenario)); }

}  // namespace bristle
