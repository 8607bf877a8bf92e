// SPDX-License-Identifier: MIT
// Observers hold the global view (ARGoS's loop functions): metrics, traces, frames.
// They read the world after each round and never steer it.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "bristle/engine/world.h"

namespace bristle {

/// Watches a run.
class Observer {
 public:
  virtual ~Observer() = default;
  /// Called once before the first round, with the initial placement (round 0).
  virtual void OnStart(const World& world) { (void)world; }
  /// Called after every round.
  virtual void OnRound(const World& world) = 0;
  /// Called once after the last round.
  virtual void OnFinish(const World& world) { (void)world; }
  /// True when the run may end now (for example: success reached and held).
  virtual bool WantsStop() const { return false; }
};

/// Named numbers an evaluator reports, in a stable order.
using MetricList = std::vector<std::pair<std::string, double>>;

/// The outcome of a run by an algorithm's success criterion.
struct Outcome {
  bool has_criterion = true;                ///< false: the behavior has no success criterion ("no criterion")
  bool success = false;                     ///< the criterion held (always false without one)
  std::optional<std::int64_t> success_round; ///< first round it held; nullopt if never
  MetricList metrics;                       ///< the algorithm's metrics
};

/// A moment of a run that an evaluator detects from its own observations (a figure panel can name it).
struct FigureEvent {
  std::string name;  ///< identifier written in render.panels, such as "first_close"
  std::string doc;   ///< one line: what holds at the event's round
};

/// An observer that judges a run.
class Evaluator : public Observer {
 public:
  /// Success and metrics so far (final after OnFinish).
  virtual Outcome Result() const = 0;
  /// The figure events this evaluator detects, in a stable order (none by default).
  virtual std::vector<FigureEvent> Events() const { return {}; }
  /// The round event `name` happened; nullopt while it has not, or for a name not in Events().
  virtual std::optional<std::int64_t> EventRound(std::string_view name) const {
    (void)name;
    return std::nullopt;
  }
};

/// Steps `world` until it has completed `max_rounds` rounds or any observer WantsStop.
/// Calls OnStart first when the world is at round 0, OnRound after each round and
/// OnFinish at the end. Returns the rounds run by this call.
std::int64_t RunRounds(World& world, std::int64_t max_rounds, std::span<Observer* const> observers);

}  // namespace bristle
