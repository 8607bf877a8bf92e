// SPDX-License-Identifier: MIT
// `scripted`: fixed commands from the scenario, for tests and contact studies.
#pragma once

#include <memory>
#include <vector>

#include "bristle/api/controller.h"
#include "bristle/api/params.h"

namespace bristle {

/// One step of a command script: from `from_round` on, drive with this command.
struct ScriptStep {
  std::int64_t from_round = 1;  ///< first round this step applies (rounds count from 1)
  Command command;              ///< speed (room units / round) and turn (radians / round)
};

/// Drives a fixed script; the last step whose from_round has come applies.
class ScriptedController final : public Controller {
 public:
  /// `script` sorted by from_round; an empty script stands still.
  explicit ScriptedController(std::vector<ScriptStep> script);
  /// The scripted command for the round, status Scripted.
  Decision Decide(const Perception& perception) override;
  /// Scripted from round 0.
  Status InitialStatus() const override { return Status::Scripted; }
  /// Bytes kept between rounds: the object plus the command table.
  std::optional<std::size_t> StateBytes() const override;

 private:
  std::vector<ScriptStep> m_script;
};

/// Parameters of `scripted`: speed, turn_deg, table, per_robot.
std::vector<ParamSpec> ScriptedParams();

/// The script robot `uid` follows under resolved `params` (throws ParamError on a malformed table row).
std::vector<ScriptStep> ScriptFor(Uid uid, const Params& params);

}  // namespace bristle
