// SPDX-License-Identifier: MIT
// Ctrl-C (SIGINT) and SIGTERM stop a run at the next round boundary, so that unwinding removes
// every temporary output and nothing half-written is left: exit code 128 + signal number.
#pragma once

#include <stdexcept>

#include "bristle/engine/observer.h"

namespace bristle::app {

/// Thrown at a round boundary after SIGINT or SIGTERM arrived.
class Interrupted : public std::runtime_error {
 public:
  /// `signal_number` is the signal that asked to stop.
  explicit Interrupted(int signal_number);
  /// The signal that asked to stop (SIGINT or SIGTERM).
  int Signal() const noexcept { return m_signal; }

 private:
  int m_signal;
};

/// Installs SIGINT and SIGTERM handlers that only record the signal (async-signal-safe).
void InstallInterruptHandlers();

/// The signal received (SIGINT or SIGTERM), or 0 when none arrived.
int InterruptSignal() noexcept;

/// Throws Interrupted when a stop was asked for.
void ThrowIfInterrupted();

/// Exit code for a run stopped by `signal_number`: 128 + the signal number (130 for SIGINT).
int InterruptExitCode(int signal_number) noexcept;

/// Ends a run at the end of the round in which a stop was asked for (throws Interrupted).
class InterruptObserver final : public Observer {
 public:
  /// Throws Interrupted once a signal arrived.
  void OnRound(const World& world) override;
};

}  // namespace bristle::app
