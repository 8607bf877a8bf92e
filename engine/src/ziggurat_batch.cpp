// SPDX-License-Identifier: MIT
// One observer's Gaussian readings with ziggurat normals, in two passes. The first is
// branch-free, so the compiler vectorises it (in the x86-64-v4 clone: 64-bit multiplies and
// gathers from the tables); it leaves NaN where a draw missed its layer's core, and the second
// pass finishes those 1.5% with the scalar ziggurat. The value is NoisyDistance's,
// max(0, truth + sigma z) with z from SnapKey's key; this file is built with -ffp-contract=off
// so that no clone fuses a multiply-add the scalar path rounds twice.
#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

#include "bristle/engine/noise.h"
#include "ziggurat.h"

namespace bristle::ziggurat {
namespace {

// The i-th robot other than index `self`, as a UID (World::Impl::Senses::OtherUid's order).
inline std::uint32_t OtherTarget(std::size_t self, std::size_t i) {
  return static_cast<std::uint32_t>(i + 1 + (i >= self ? 1U : 0U));
}

std::uint32_t Target(const std::uint32_t* uids, std::size_t self, std::size_t i) {
  return uids != nullptr ? uids[i] : OtherTarget(self, i);
}

// Locals and restrict-qualified pointers: a store to out[i] then cannot change an input, which
// would force reloads and stop the vectoriser.
template <bool kListed>
inline void CoreLoop(const Batch& batch, const std::uint32_t* __restrict uids, std::size_t self, std::size_t count,
                     double* __restrict out) {
  const std::uint64_t* __restrict accept = kTables.accept.data();
  const double* __restrict width = kTables.width.data();
  const double* __restrict xs = batch.xs;
  const double* __restrict ys = batch.ys;
  const double x0 = batch.x0;
  const double y0 = batch.y0;
  const std::uint64_t snap_key = batch.snap_key;
  const std::uint64_t observer_bits = batch.observer_bits;
  const double sigma = batch.sigma;
  for (std::size_t i = 0; i < count; ++i) {
    const std::uint32_t target = kListed ? uids[i] : OtherTarget(self, i);
    const double dx = xs[target - 1] - x0;
    const double dy = ys[target - 1] - y0;
    const double truth = std::sqrt(dx * dx + dy * dy);
    const std::uint64_t key = Mix64(snap_key ^ (observer_bits | target));
    const std::uint64_t layer = key & 0xFFU;
    const std::uint64_t magnitude = key >> 12U;
    const double x = static_cast<double>(static_cast<std::int64_t>(magnitude)) * width[layer];
    // Bit 8 of the key moved onto the sign bit: the value Normal's negation gives, without a branch.
    const double deviate = std::bit_cast<double>(std::bit_cast<std::uint64_t>(x) ^ ((key & 0x100U) << 55U));
    const double reading = std::max(0.0, truth + sigma * deviate);
    out[i] = magnitude < accept[layer] ? reading : std::numeric_limits<double>::quiet_NaN();
  }
}

inline void Core(const Batch& batch, const std::uint32_t* uids, std::size_t self, std::size_t count, double* out) {
  if (uids != nullptr) {
    CoreLoop<true>(batch, uids, self, count, out);
  } else {
    CoreLoop<false>(batch, uids, self, count, out);
  }
}

// GCC on x86-64 only: other targets have no x86-64-v4, and clang 14's dispatcher for
// target_clones never picks the clone (it tests the CPU vendor field against 0), so there the
// baseline code runs alone.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define BRISTLE_ZIGGURAT_CLONES __attribute__((target_clones("arch=x86-64-v4", "default")))
#else
#define BRISTLE_ZIGGURAT_CLONES
#endif

BRISTLE_ZIGGURAT_CLONES void CoreCloned(const Batch& batch, const std::uint32_t* uids, std::size_t self,
                                        std::size_t count, double* out) {
  Core(batch, uids, self, count, out);
}

// The readings whose first key missed its layer's core.
void Finish(const Batch& batch, const std::uint32_t* uids, std::size_t self, std::size_t count, double* out) {
  for (std::size_t i = 0; i < count; ++i) {
    if (!std::isnan(out[i])) continue;
    const std::uint32_t target = Target(uids, self, i);
    const double dx = batch.xs[target - 1] - batch.x0;
    const double dy = batch.ys[target - 1] - batch.y0;
    const double deviate = Slow(Mix64(batch.snap_key ^ (batch.observer_bits | target)));
    out[i] = std::max(0.0, std::sqrt(dx * dx + dy * dy) + batch.sigma * deviate);
  }
}

}  // namespace

void GaussianReadings(const Batch& batch, const std::uint32_t* uids, std::size_t self, std::size_t count, double* out) {
  CoreCloned(batch, uids, self, count, out);
  Finish(batch, uids, self, count, out);
}

void GaussianReadingsPortable(const Batch& batch, const std::uint32_t* uids, std::size_t self, std::size_t count,
                              double* out) {
  Core(batch, uids, self, count, out);
  Finish(batch, uids, self, count, out);
}

}  // namespace bristle::ziggurat
