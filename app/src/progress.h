// SPDX-License-Identifier: MIT
// The progress bar on standard error: rounds done, rounds per second, time left.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

#include "bristle/engine/observer.h"

namespace bristle::app {

/// True when standard error is a terminal (the only case a bar is drawn).
bool StderrIsTerminal();

/// Draws "label [=====>    ] 1200/3000 rounds  850 rounds/s  ETA 2 s" at most ten times a second.
class ProgressBar final : public Observer {
 public:
  /// A bar for `total` rounds; draws nothing unless `enabled`.
  ProgressBar(std::string label, std::int64_t total, bool enabled);
  /// Redraws when a tenth of a second has passed.
  void OnRound(const World& world) override;
  /// Draws the final state and ends the line.
  void OnFinish(const World& world) override;

 private:
  void Draw(std::int64_t done, bool final);
  std::string m_label;
  std::int64_t m_total;
  bool m_enabled;
  std::chrono::steady_clock::time_point m_start;
  std::chrono::steady_clock::time_point m_last;
};

}  // namespace bristle::app
