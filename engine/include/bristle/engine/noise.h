// SPDX-License-Identifier: MIT
// Counter-based randomness: every random number is a pure function of what it is
// for, so query order, laziness and threads never change a result.
#pragma once

#include <cstdint>

#include "bristle/engine/defs.h"

namespace bristle {

/// SplitMix64's finalizer: a bijective 64-bit mix.
std::uint64_t Mix64(std::uint64_t value);

/// Key of one reading: a hash of (seed, round, observer, target).
std::uint64_t ReadingKey(std::uint64_t seed, std::int64_t round, std::uint32_t observer, std::uint32_t target);

/// Uniform number in [0, 1) from a key (53 random bits).
double UniformFromKey(std::uint64_t key);

/// Standard normal number from a key (Box-Muller on two uniforms derived from it).
double NormalFromKey(std::uint64_t key);

/// The distance a sensor reports for `true_distance` (room units) under `sensing`; never negative.
double NoisyDistance(const SensingDef& sensing, double true_distance, std::uint64_t key);

/// Target id under which a beacon's readings are keyed (beacon index with the top bit set).
constexpr std::uint32_t BeaconTargetId(std::uint32_t beacon_index) { return 0x80000000U | beacon_index; }

}  // namespace bristle
