// SPDX-License-Identifier: MIT
#include "bristle/behaviors/leader_tracker.h"

#include "bristle/behaviors/portable_math.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace bristle {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;

float Wrap(float angle) {
  while (angle > kPi) angle -= 2.0F * kPi;
  while (angle <= -kPi) angle += 2.0F * kPi;
  return angle;
}

using Matrix3 = std::array<std::array<float, 3>, 3>;

Matrix3 Unpack(const std::array<float, 6>& p) { return {{{p[0], p[1], p[2]}, {p[1], p[3], p[4]}, {p[2], p[4], p[5]}}}; }

std::array<float, 6> Pack(const Matrix3& m) { return {m[0][0], m[0][1], m[0][2], m[1][1], m[1][2], m[2][2]}; }

}  // namespace

void LeaderTracker::Predict(const Command& own, const Command& leader) {
  if (!m_started) return;
  // Each robot drives its arc along the mid-round heading, as the engine does.
  // portable:: functions, not libm's, so that the host and the firmware decide the same bits.
  const auto leader_speed = static_cast<float>(leader.speed);
  const auto leader_turn = static_cast<float>(leader.turn);
  const auto own_speed = static_cast<float>(own.speed);
  const auto own_turn = static_cast<float>(own.turn);
  const float leader_x = leader_speed * portable::Cos(0.5F * leader_turn);
  const float leader_y = leader_speed * portable::Sin(0.5F * leader_turn);
  const float own_x = own_speed * portable::Cos(0.5F * own_turn);
  const float own_y = own_speed * portable::Sin(0.5F * own_turn);
  const float cos_own = portable::Cos(own_turn);
  const float sin_own = portable::Sin(own_turn);
  const float turn_difference = leader_turn - own_turn;
  const float position_variance = m_config.position_noise * m_config.position_noise;
  const float heading_variance = m_config.heading_noise * m_config.heading_noise;
  for (Hypothesis& h : m_bank) {
    const float c = portable::Cos(h.state[2]);
    const float s = portable::Sin(h.state[2]);
    // The leader's step in this robot's frame, and its derivative by the relative heading.
    const float step_x = c * leader_x - s * leader_y;
    const float step_y = s * leader_x + c * leader_y;
    const float grad_x = -s * leader_x - c * leader_y;
    const float grad_y = c * leader_x - s * leader_y;
    const float qx = h.state[0] + step_x - own_x;
    const float qy = h.state[1] + step_y - own_y;
    h.state[0] = cos_own * qx + sin_own * qy;
    h.state[1] = -sin_own * qx + cos_own * qy;
    h.state[2] = Wrap(h.state[2] + turn_difference);
    const Matrix3 f{{{cos_own, sin_own, cos_own * grad_x + sin_own * grad_y},
                     {-sin_own, cos_own, -sin_own * grad_x + cos_own * grad_y},
                     {0.0F, 0.0F, 1.0F}}};
    const Matrix3 p = Unpack(h.covariance);
    Matrix3 fp{};
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        for (int k = 0; k < 3; ++k) fp[i][j] += f[i][k] * p[k][j];
      }
    }
    Matrix3 next{};
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        for (int k = 0; k < 3; ++k) next[i][j] += fp[i][k] * f[j][k];
      }
    }
    next[0][0] += position_variance;
    next[1][1] += position_variance;
    next[2][2] += heading_variance;
    h.covariance = Pack(next);
  }
}

void LeaderTracker::Update(double range) {
  const auto z = static_cast<float>(range);
  const float r2 = m_config.range_sigma * m_config.range_sigma;
  if (!m_started) {
    for (int k = 0; k < kHypotheses; ++k) Seed(m_bank[static_cast<std::size_t>(k)], k, z, 0.0F);
    m_started = true;
    m_nextSeed = 0;
    return;
  }
  for (Hypothesis& h : m_bank) {
    const float predicted = std::max(std::sqrt(h.state[0] * h.state[0] + h.state[1] * h.state[1]), 1e-3F);
    const float hx = h.state[0] / predicted;
    const float hy = h.state[1] / predicted;
    const Matrix3 p = Unpack(h.covariance);
    const std::array<float, 3> ph{p[0][0] * hx + p[0][1] * hy, p[1][0] * hx + p[1][1] * hy,
                                  p[2][0] * hx + p[2][1] * hy};
    const float innovation_variance = hx * ph[0] + hy * ph[1] + r2;
    const float innovation = z - predicted;
    Matrix3 next = p;
    for (int i = 0; i < 3; ++i) {
      h.state[static_cast<std::size_t>(i)] += ph[static_cast<std::size_t>(i)] / innovation_variance * innovation;
      for (int j = 0; j < 3; ++j) {
        next[i][j] -= ph[static_cast<std::size_t>(i)] * ph[static_cast<std::size_t>(j)] / innovation_variance;
      }
    }
    h.state[2] = Wrap(h.state[2]);
    h.covariance = Pack(next);
    h.log_likelihood = m_config.forgetting * h.log_likelihood -
                       0.5F * (innovation * innovation / innovation_variance + portable::Log(innovation_variance));
  }
}

void LeaderTracker::Seed(Hypothesis& h, int sector, float range, float log_likelihood) const {
  // Sector k: bearing (k mod 8) x 45 degrees, relative heading one of four 90-degree quarters.
  const float tangential = std::max(range, 0.1F) * kPi / 8.0F;
  const float radial2 = m_config.range_sigma * m_config.range_sigma + 0.05F * 0.05F;
  const float heading_sd = kPi / 4.0F;
  const float bearing = static_cast<float>(sector % 8) * kPi / 4.0F;
  const float heading = Wrap((static_cast<float>(sector / 8 % 4) + 0.5F) * kPi / 2.0F - kPi);
  const float ux = portable::Cos(bearing);
  const float uy = portable::Sin(bearing);
  h.state = {range * ux, range * uy, heading};
  const float t2 = tangential * tangential;
  h.covariance = {
      radial2 * ux * ux + t2 * uy * uy, (radial2 - t2) * ux * uy, 0.0F, radial2 * uy * uy + t2 * ux * ux, 0.0F,
      heading_sd * heading_sd};
  h.log_likelihood = log_likelihood;
}

void LeaderTracker::Reseed(double range) {
  if (!m_started) return;
  // The least likely hypothesis starts again at the current reading, one sector after the last re-seeded,
  // so that a bank that settled on a wrong pose (a collision, a near-mirror motion) can recover.
  Hypothesis* worst = &m_bank[0];
  float best = m_bank[0].log_likelihood;
  for (Hypothesis& h : m_bank) {
    if (h.log_likelihood < worst->log_likelihood) worst = &h;
    best = std::max(best, h.log_likelihood);
  }
  Seed(*worst, m_nextSeed, static_cast<float>(range), best - m_config.reseed_margin);
  m_nextSeed = (m_nextSeed + 1) % kHypotheses;
}

LeaderEstimate LeaderTracker::Best() const {
  const Hypothesis* best = &m_bank[0];
  for (const Hypothesis& h : m_bank) {
    if (h.log_likelihood > best->log_likelihood) best = &h;
  }
  LeaderEstimate estimate;
  estimate.x = best->state[0];
  estimate.y = best->state[1];
  estimate.heading = best->state[2];
  estimate.position_sd = std::sqrt(std::max(best->covariance[0], best->covariance[3]));
  estimate.heading_sd = std::sqrt(std::max(best->covariance[5], 0.0F));
  return estimate;
}

}  // namespace bristle
