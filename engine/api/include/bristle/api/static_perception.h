// SPDX-License-Identifier: MIT
// A hand-made Perception for behavior unit tests: no engine, no physics.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "bristle/api/controller.h"

namespace bristle {

/// A Perception whose readings and inbox are set by hand (for tests and tools).
class StaticPerception final : public Perception {
 public:
  Uid self = 1;                                       ///< this robot's UID
  std::int64_t round = 1;                             ///< current round
  int robot_count = 1;                                ///< n
  std::map<Uid, double> distances;                    ///< readable robots and their distances (room units)
  std::map<std::string, double, std::less<>> beacons; ///< beacon distances by name (room units)
  std::vector<Message> inbox;                         ///< delivered messages (keep them in sender order)

  /// This robot's UID.
  Uid Self() const override { return self; }
  /// Current round.
  std::int64_t Round() const override { return round; }
  /// n.
  int RobotCount() const override { return robot_count; }
  /// Number of entries in `distances`.
  std::size_t NeighborCount() const override { return distances.size(); }
  /// i-th key of `distances`.
  Uid NeighborAt(std::size_t i) const override;
  /// Entry of `distances`, or nullopt.
  std::optional<double> Distance(Uid target) const override;
  /// Entry of `beacons`, or nullopt.
  std::optional<double> BeaconDistance(std::string_view name) const override;
  /// inbox.size().
  std::size_t InboxSize() const override { return inbox.size(); }
  /// inbox[i].
  const Message& InboxAt(std::size_t i) const override { return inbox.at(i); }
  /// `inbox` as a view.
  InboxView Inbox() const override { return InboxView::Contiguous(inbox.data(), inbox.size()); }
};

}  // namespace bristle
