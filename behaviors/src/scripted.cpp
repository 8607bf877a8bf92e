// SPDX-License-Identifier: MIT
#include "bristle/behaviors/scripted.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

namespace bristle {
namespace {
constexpr double kRadiansPerDegree = std::numbers::pi / 180.0;

std::int64_t RoundFrom(double value, const char* key) {
  if (value < 1.0 || value != std::floor(value)) {
    throw ParamError(key, std::string("behavior.params.") + key + ": the from_round column must be a whole round >= 1");
  }
  return static_cast<std::int64_t>(value);
}
}  // namespace

ScriptedController::ScriptedController(std::vector<ScriptStep> script) : m_script(std::move(script)) {
  std::stable_sort(m_script.begin(), m_script.end(),
                   [](const ScriptStep& a, const ScriptStep& b) { return a.from_round < b.from_round; });
}

Decision ScriptedController::Decide(const Perception& perception) {
  Decision decision;
  decision.status = Status::Scripted;
  for (const auto& step : m_script) {
    if (step.from_round > perception.Round()) break;
    decision.command = step.command;
  }
  return decision;
}

std::optional<std::size_t> ScriptedController::StateBytes() const {
  return sizeof(*this) + m_script.size() * sizeof(ScriptStep);
}

std::vector<ParamSpec> ScriptedParams() {
  return {
      {"speed", ParamType::Real, 0.1, 0.0, 1.0, {}, "forward distance per round (room units; clamped to robot.max_step)"},
      {"turn_deg", ParamType::Real, 0.0, -180.0, 180.0, {}, "heading change per round (degrees, + counterclockwise)"},
      {"table", ParamType::Table, ParamTable{}, 0, 0, {},
       "rows [from_round, speed, turn_deg] for every robot; replaces speed/turn_deg from each row's round on"},
      {"per_robot", ParamType::Table, ParamTable{}, 0, 0, {},
       "rows [uid, from_round, speed, turn_deg]: a robot with any rows follows only its own rows"},
  };
}

std::vector<ScriptStep> ScriptFor(Uid uid, const Params& params) {
  std::vector<ScriptStep> own;
  for (const auto& row : params.Table("per_robot")) {
    if (row.size() != 4) throw ParamError("per_robot", "behavior.params.per_robot rows must be [uid, from_round, speed, turn_deg]");
    if (row[0] != static_cast<double>(uid)) continue;
    own.push_back({RoundFrom(row[1], "per_robot"), {row[2], row[3] * kRadiansPerDegree}});
  }
  if (!own.empty()) return own;
  std::vector<ScriptStep> script{{1, {params.Real("speed"), params.Real("turn_deg") * kRadiansPerDegree}}};
  for (const auto& row : params.Table("table")) {
    if (row.size() != 3) throw ParamError("table", "behavior.params.table rows must be [from_round, speed, turn_deg]");
    script.push_back({RoundFrom(row[0], "table"), {row[1], row[2] * kRadiansPerDegree}});
  }
  return script;
}

}  // namespace bristle
