// SPDX-License-Identifier: MIT
// Plain-text outputs every run can write: the per-round trace and the contact list.
#pragma once

#include <ostream>

#include "bristle/engine/observer.h"

namespace bristle {

/// Writes trace.csv rows "round,uid,x,y,heading,status" for round 0 and every round after.
class TraceWriter final : public Observer {
 public:
  /// Writes the header line to `out` now; rows follow as rounds are observed.
  explicit TraceWriter(std::ostream& out);
  /// Rows for the initial placement (round 0).
  void OnStart(const World& world) override;
  /// Rows for the round just completed.
  void OnRound(const World& world) override;

 private:
  void WriteRows(const World& world);
  std::ostream& m_out;
};

/// Writes contacts.csv: "begin_round,end_round,a,b,kind,peak_impulse,x,y,approach_speed" (b is a wall name for
/// walls; end_round is empty for contacts still touching at the end; x, y the point where the bodies first touched,
/// room units; approach_speed their closing normal speed then, room units per round).
void WriteContactsCsv(const ContactLog& log, std::ostream& out);

/// Writes robots.csv: "uid,contacts,contact_rounds,jam_rounds,path_length" per robot (contacts begun, rounds in
/// contact with an open contact counted to the last round, jammed rounds, distance travelled in room units).
void WriteRobotsCsv(const World& world, std::ostream& out);

}  // namespace bristle
