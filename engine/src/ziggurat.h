// SPDX-License-Identifier: MIT
// The ziggurat's fast path, inline for the batch sensing loop (noise.cpp has the rest).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace bristle::ziggurat {

/// Number of layers; a key's low 8 bits pick one.
inline constexpr int kLayers = 256;

/// Marsaglia & Tsang's tables for 52-bit magnitudes (built once in noise.cpp).
struct Tables {
  std::array<std::uint64_t, kLayers> accept{};  ///< magnitudes below this lie inside the curve
  std::array<double, kLayers> width{};          ///< layer width / 2^52: magnitude x width = the deviate
  std::array<double, kLayers> height{};         ///< exp(-x^2 / 2) at the layer's right edge
};

/// The tables, built before main.
extern const Tables kTables;

/// The rest of a draw whose first key fell outside its layer's rectangle core (1.5% of keys).
double Slow(std::uint64_t key);

/// Standard normal deviate from `key`: bits 0-7 the layer, bit 8 the sign, bits 12-63 the magnitude.
inline double Normal(std::uint64_t key) {
  const auto layer = static_cast<unsigned>(key & 0xFFU);
  const std::uint64_t magnitude = key >> 12U;
  if (magnitude < kTables.accept[layer]) [[likely]] {
    const double x = static_cast<double>(magnitude) * kTables.width[layer];
    return (key & 0x100U) != 0 ? -x : x;
  }
  return Slow(key);
}

/// One observer's Gaussian readings: snapshot positions, its own position, its keys and sigma.
struct Batch {
  const double* xs;             ///< snapshot x of every robot (room units)
  const double* ys;             ///< snapshot y of every robot (room units)
  double x0;                    ///< the observer's x (room units)
  double y0;                    ///< the observer's y (room units)
  std::uint64_t snap_key;       ///< ReadingKey's chain up to its last mix (World::Impl::snap_key)
  std::uint64_t observer_bits;  ///< the observer's UID << 32
  double sigma;                 ///< noise standard deviation (room units)
};

/// out[i] = max(0, distance to target i + sigma z) for the targets uids[0 .. count) (or, with
/// uids null, everyone but index `self` in UID order), z the ziggurat normal of the reading's
/// key: NoisyDistance's bits, through the fastest clone this CPU runs.
void GaussianReadings(const Batch& batch, const std::uint32_t* uids, std::size_t self, std::size_t count, double* out);

/// The same through the baseline x86-64 code only (tests compare it with the clone a CPU picks).
void GaussianReadingsPortable(const Batch& batch, const std::uint32_t* uids, std::size_t self, std::size_t count,
                              double* out);

}  // namespace bristle::ziggurat
