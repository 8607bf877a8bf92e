// SPDX-License-Identifier: MIT
#include "bristle/engine/noise.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "ziggurat.h"

namespace bristle {

namespace ziggurat {
namespace {

// Right edge of the base layer for 256 layers of equal area (Marsaglia & Tsang 2000; numpy's
// ziggurat_nor_r). The common area follows from it, so the top layer closes at x = 0 exactly.
constexpr double kBaseEdge = 3.6541528853610088;
constexpr double kMagnitudeScale = 0x1.0p52;

double Curve(double x) { return std::exp(-0.5 * x * x); }

// Layer i (1 .. 255) is the rectangle [0, x_i] x [f(x_i), f(x_{i-1})] with x_255 = kBaseEdge and
// x_0 = 0; layer 0 is the base [0, area / f(kBaseEdge)] x [0, f(kBaseEdge)] with the tail.
Tables Build() noexcept {
  Tables tables;
  const double area =
      kBaseEdge * Curve(kBaseEdge) + std::sqrt(std::numbers::pi / 2.0) * std::erfc(kBaseEdge / std::numbers::sqrt2);
  const double base_width = area / Curve(kBaseEdge);
  tables.accept[0] = static_cast<std::uint64_t>(kBaseEdge / base_width * kMagnitudeScale);
  tables.accept[1] = 0;
  tables.width[0] = base_width / kMagnitudeScale;
  tables.width[kLayers - 1] = kBaseEdge / kMagnitudeScale;
  tables.height[0] = 1.0;
  tables.height[kLayers - 1] = Curve(kBaseEdge);
  double edge = kBaseEdge;
  for (int i = kLayers - 2; i >= 1; --i) {
    const double inner = std::sqrt(-2.0 * std::log(area / edge + Curve(edge)));
    tables.accept[static_cast<std::size_t>(i) + 1] = static_cast<std::uint64_t>(inner / edge * kMagnitudeScale);
    edge = inner;
    tables.height[static_cast<std::size_t>(i)] = Curve(edge);
    tables.width[static_cast<std::size_t>(i)] = edge / kMagnitudeScale;
  }
  return tables;
}

// A uniform number in (0, 1], for logarithms.
double OpenAtZero(std::uint64_t key) { return 1.0 - UniformFromKey(key); }

}  // namespace

const Tables kTables = Build();

double Slow(std::uint64_t key) {
  const bool negative = (key & 0x100U) != 0;
  for (;;) {
    const auto layer = static_cast<unsigned>(key & 0xFFU);
    const std::uint64_t magnitude = key >> 12U;
    const double x = static_cast<double>(magnitude) * kTables.width[layer];
    if (magnitude < kTables.accept[layer]) return negative ? -x : x;
    if (layer == 0) {
      // Beyond the base edge: Marsaglia's exponential rejection for the normal tail.
      for (;;) {
        key = Mix64(key);
        const double beyond = -std::log(OpenAtZero(key)) / kBaseEdge;
        key = Mix64(key);
        const double exponential = -std::log(OpenAtZero(key));
        if (exponential + exponential >= beyond * beyond) return negative ? -(kBaseEdge + beyond) : kBaseEdge + beyond;
      }
    }
    // In the wedge between the layer's core and its right edge: accept under the curve.
    key = Mix64(key);
    const double y = kTables.height[layer] + UniformFromKey(key) * (kTables.height[layer - 1] - kTables.height[layer]);
    if (y < Curve(x)) return negative ? -x : x;
    key = Mix64(key);
  }
}

}  // namespace ziggurat

std::uint64_t ReadingKey(std::uint64_t seed, std::int64_t round, std::uint32_t observer, std::uint32_t target) {
  // Chained mixing: a change in any one input scrambles every bit of the key.
  std::uint64_t key = Mix64(seed ^ 0x5EB5E5B0B0B0ULL);
  key = Mix64(key ^ static_cast<std::uint64_t>(round));
  key = Mix64(key ^ ((static_cast<std::uint64_t>(observer) << 32U) | target));
  return key;
}

double UniformFromKey(std::uint64_t key) { return static_cast<double>(key >> 11U) * 0x1.0p-53; }

double NormalFromKey(std::uint64_t key) {
  // 1 - u lies in (0, 1], so the logarithm is finite.
  const double u1 = 1.0 - UniformFromKey(key);
  const double u2 = UniformFromKey(Mix64(key));
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

double ZigguratNormalFromKey(std::uint64_t key) { return ziggurat::Normal(key); }

double NormalFromKey(std::uint64_t key, NormalSampler sampler) {
  return sampler == NormalSampler::Ziggurat ? ziggurat::Normal(key) : NormalFromKey(key);
}

std::uint64_t StreamKey(std::uint64_t key, KeyStream stream) {
  return Mix64(key ^ (static_cast<std::uint64_t>(stream) * 0xD1B54A32D192ED03ULL));
}

double Quantize(double value, int bits, double full_scale) {
  if (bits <= 0 || full_scale <= 0.0) return value;
  const double levels = std::ldexp(1.0, bits) - 1.0;
  const double step = full_scale / levels;
  return std::round(std::clamp(value, 0.0, full_scale) / step) * step;
}

double NoisyDistance(const SensingDef& sensing, double true_distance, std::uint64_t key, double full_scale) {
  double reading = true_distance;
  switch (sensing.noise) {
    case NoiseKind::Gaussian:
    case NoiseKind::Outlier:
      if (sensing.sigma > 0.0) reading = true_distance + sensing.sigma * NormalFromKey(key, sensing.normal_sampler);
      break;
    case NoiseKind::LogNormal:
      if (sensing.sigma > 0.0)
        reading = true_distance * std::exp(sensing.sigma * NormalFromKey(key, sensing.normal_sampler));
      break;
  }
  if (sensing.noise == NoiseKind::Outlier && sensing.outlier_fraction > 0.0 &&
      UniformFromKey(StreamKey(key, KeyStream::Outlier)) < sensing.outlier_fraction) {
    const double top = sensing.outlier_max > 0.0 ? sensing.outlier_max : full_scale;
    reading = top * UniformFromKey(StreamKey(key, KeyStream::OutlierValue));
  }
  return Quantize(std::max(0.0, reading), sensing.bits, full_scale);
}

}  // namespace bristle
