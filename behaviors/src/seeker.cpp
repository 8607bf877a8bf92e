// SPDX-License-Identifier: MIT
#include "bristle/behaviors/seeker.h"

namespace bristle {

DerivativeSeeker::DerivativeSeeker(const SeekerConfig& config) : m_config(config), m_filter(config.filter) {}

void DerivativeSeeker::Restart() {
  m_phase = Phase::Turning;
  // The straight run's derivatives say nothing about the turn that follows: the minimum
  // test needs two derivatives measured while turning.
  m_derivative.reset();
  ++m_restarts;
}

void DerivativeSeeker::ForgetHistory() {
  m_filter.Reset();
  m_derivative.reset();
}

Command DerivativeSeeker::Step(std::optional<double> signal) {
  Feed(signal);
  return Act();
}

std::optional<double> DerivativeSeeker::Feed(std::optional<double> signal) {
  m_present = signal.has_value();
  if (!signal) {
    ForgetHistory();
    return std::nullopt;
  }
  // Eqn (2) / (9): with no filter the rate is the raw finite difference s(t) - s(t-1);
  // a filter supplies its own estimate of ds (the alpha-beta tracker's velocity).
  const FilterOutput out = m_filter.Update(*signal);
  m_previous = m_derivative;
  m_derivative = out.rate;
  return out.value;
}

Command DerivativeSeeker::Act() {
  if (!m_present) {
    if (m_phase == Phase::Straight) return {m_config.speed, 0.0};
    if (m_phase == Phase::Correcting) {
      if (--m_correctionLeft <= 0) m_phase = Phase::Straight;
      return {m_config.speed, -m_config.turn};
    }
    return TurnCommand();
  }
  const std::optional<double> derivative = m_derivative;
  const std::optional<double> previous = m_previous;

  switch (m_phase) {
    case Phase::Turning: {
      // Eqns (3) and (4): the derivative rose and is still negative, so the previous
      // round was the minimum. The depth condition asks that minimum to be a real
      // approach, not a noisy wiggle (pitfalls note: about half a full-speed approach).
      const bool minimum = derivative && previous && *derivative > *previous && *derivative < 0.0 &&
                           *previous <= -m_config.min_depth;
      if (minimum) {
        ++m_minima;
        if (m_config.correction_rounds > 0) {
          m_phase = Phase::Correcting;
          m_correctionLeft = m_config.correction_rounds - 1;
          if (m_correctionLeft == 0) m_phase = Phase::Straight;
          return {m_config.speed, -m_config.turn};
        }
        m_phase = Phase::Straight;
        return {m_config.speed, 0.0};
      }
      return TurnCommand();
    }
    case Phase::Correcting:
      if (--m_correctionLeft <= 0) m_phase = Phase::Straight;
      return {m_config.speed, -m_config.turn};
    case Phase::Straight: {
      const bool passed = derivative && (m_config.restart_on_no_progress ? *derivative >= 0.0 : *derivative > 0.0);
      if (passed) {
        Restart();
        return TurnCommand();
      }
      return {m_config.speed, 0.0};
    }
  }
  return TurnCommand();
}

}  // namespace bristle
