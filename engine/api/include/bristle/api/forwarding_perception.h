// SPDX-License-Identifier: MIT
// A Perception that passes every sense on to another one: derive from it and override what
// a wrapper changes (count, meter or fault the readings) without restating the rest.
// The batch calls (Neighbors, NeighborDistances, Inbox) are not forwarded: the base class's
// defaults build them from this wrapper's per-call senses, so an override of Distance or
// InboxAt also governs them.
#pragma once

#include "bristle/api/controller.h"

namespace bristle {

/// Forwards every call to `inner`, which must outlive it.
class ForwardingPerception : public Perception {
 public:
  /// Wraps `inner`.
  explicit ForwardingPerception(const Perception& inner) : m_inner(inner) {}
  /// inner's Self().
  Uid Self() const override { return m_inner.Self(); }
  /// inner's Round().
  std::int64_t Round() const override { return m_inner.Round(); }
  /// inner's RobotCount().
  int RobotCount() const override { return m_inner.RobotCount(); }
  /// inner's NeighborCount().
  std::size_t NeighborCount() const override { return m_inner.NeighborCount(); }
  /// inner's NeighborAt(i).
  Uid NeighborAt(std::size_t i) const override { return m_inner.NeighborAt(i); }
  /// inner's Distance(target) (room units).
  std::optional<double> Distance(Uid target) const override { return m_inner.Distance(target); }
  /// inner's BeaconDistance(name) (room units).
  std::optional<double> BeaconDistance(std::string_view name) const override { return m_inner.BeaconDistance(name); }
  /// inner's InboxSize().
  std::size_t InboxSize() const override { return m_inner.InboxSize(); }
  /// inner's InboxAt(i).
  const Message& InboxAt(std::size_t i) const override { return m_inner.InboxAt(i); }

 protected:
  /// The wrapped perception.
  const Perception& Inner() const { return m_inner; }

 private:
  const Perception& m_inner;
};

}  // namespace bristle
