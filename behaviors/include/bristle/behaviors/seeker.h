// SPDX-License-Identifier: MIT
// The paper's turn-until-minimum search (Eqns (2)-(4) and (9)-(11)), shared by
// rendezvous_leader, follow_leader (far followers) and com_rendezvous. It sees one
// scalar signal a round (d_iL, or D_i) and never knows where the goal is.
#pragma once

#include <cstdint>
#include <optional>

#include "bristle/api/controller.h"
#include "bristle/api/filters.h"

namespace bristle {

/// How the search behaves; literal = depth 0 and restart only on a strictly positive derivative.
struct SeekerConfig {
  double speed = 0.10;             ///< forward distance while searching (room units / round)
  double turn = 0.17453292519943295;  ///< heading change while turning (radians / round; + counterclockwise)
  double min_depth = 0.0;          ///< a minimum counts only when the derivative there is <= -min_depth (room units / round); 0 = the paper's test
  bool restart_on_no_progress = false;  ///< leave the straight run when the derivative is >= 0 (robust) instead of > 0
  int correction_rounds = 1;       ///< rounds of opposite turn after the minimum is seen (rounds)
  FilterConfig filter;             ///< filter on the signal; its rate replaces the raw difference in (2)/(9) (kind None = the paper)
};

/// One robot's search state machine: Turning -> Correcting -> Straight -> (restart) Turning.
class DerivativeSeeker {
 public:
  /// Phase of the search.
  enum class Phase : std::uint8_t {
    Turning,     ///< turning while moving forward, watching for the minimum of the derivative
    Correcting,  ///< the short turn opposite to the search turn
    Straight,    ///< heading straight for the goal
  };

  /// A seeker that starts in Turning.
  explicit DerivativeSeeker(const SeekerConfig& config);
  /// This round's command from this round's signal (filtered first, when a filter is set); a
  /// missing reading keeps the phase's command and forgets the history, so no derivative spans the gap.
  Command Step(std::optional<double> signal);
  /// First half of Step: feeds this round's signal to the filter and returns the filtered
  /// value (the raw one with no filter; nullopt for a missing reading). Follow with Act.
  std::optional<double> Feed(std::optional<double> signal);
  /// Second half of Step: this round's command from the signal given to Feed.
  Command Act();
  /// Back to Turning, as on a restart (counts a restart).
  void Restart();
  /// Forgets the signal history without changing phase (for a robot that resumes after standing).
  void ForgetHistory();
  /// Current phase.
  Phase CurrentPhase() const { return m_phase; }
  /// The last derivative (2)/(9), if two consecutive readings exist (room units / round).
  std::optional<double> LastDerivative() const { return m_derivative; }
  /// Restarts so far (straight runs that ended by the derivative test).
  std::int64_t Restarts() const { return m_restarts; }
  /// Minima accepted so far (turn phases that ended in a correction).
  std::int64_t Minima() const { return m_minima; }
  /// The configuration in use.
  const SeekerConfig& Config() const { return m_config; }
  /// Readings the signal filter rejected so far (Hampel only).
  std::int64_t Rejected() const { return m_filter.Rejected(); }

 private:
  Command TurnCommand() const { return {m_config.speed, m_config.turn}; }
  SeekerConfig m_config;
  ScalarFilter m_filter;                      // the signal's filter; its rate is ds
  Phase m_phase = Phase::Turning;
  std::optional<double> m_derivative;         // ds(t)
  std::optional<double> m_previous;           // ds(t-1)
  bool m_present = false;                     // this round's signal was readable
  int m_correctionLeft = 0;
  std::int64_t m_restarts = 0;
  std::int64_t m_minima = 0;
};

}  // namespace bristle
