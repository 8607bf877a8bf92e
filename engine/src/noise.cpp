// SPDX-License-Identifier: MIT
#include "bristle/engine/noise.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace bristle {

std::uint64_t Mix64(std::uint64_t value) {
  value += 0x9E3779B97F4A7C15ULL;
  value = (value ^ (value >> 30U)) * 0xBF58476D1CE4E5B9ULL;
  value = (value ^ (value >> 27U)) * 0x94D049BB133111EBULL;
  return value ^ (value >> 31U);
}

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
      if (sensing.sigma > 0.0) reading = true_distance + sensing.sigma * NormalFromKey(key);
      break;
    case NoiseKind::LogNormal:
      if (sensing.sigma > 0.0) reading = true_distance * std::exp(sensing.sigma * NormalFromKey(key));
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
