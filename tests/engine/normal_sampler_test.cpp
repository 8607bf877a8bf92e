// SPDX-License-Identifier: MIT
// sensing.normal_sampler: the ziggurat draws standard normal deviates (moments, the whole
// distribution function, the tail beyond the base layer), and Box-Muller stays the default stream.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "bristle/engine/noise.h"
#include "ziggurat.h"

namespace bristle {
namespace {

constexpr int kDraws = 2000000;

std::vector<double> ZigguratDraws() {
  std::vector<double> draws(kDraws);
  for (int i = 0; i < kDraws; ++i)
    draws[i] = ZigguratNormalFromKey(ReadingKey(11, i / 1000, static_cast<std::uint32_t>(i % 1000), 3));
  return draws;
}

double NormalCdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

// Fraction of draws with |z| > threshold against the normal's 2 (1 - Phi(threshold)), within 5
// binomial standard errors.
void ExpectTwoSidedTail(const std::vector<double>& draws, double threshold) {
  const double expected = 2.0 * (1.0 - NormalCdf(threshold));
  const auto beyond = std::count_if(draws.begin(), draws.end(), [&](double z) { return std::abs(z) > threshold; });
  const double error = std::sqrt(expected * (1.0 - expected) / kDraws);
  EXPECT_NEAR(static_cast<double>(beyond) / kDraws, expected, 5.0 * error) << "beyond " << threshold;
}

TEST(NormalSampler, ZigguratHasTheStandardNormalsMoments) {
  const std::vector<double> draws = ZigguratDraws();
  double sum = 0.0;
  for (const double z : draws) sum += z;
  const double mean = sum / kDraws;
  double second = 0.0;
  double third = 0.0;
  double fourth = 0.0;
  for (const double z : draws) {
    const double d = z - mean;
    second += d * d;
    third += d * d * d;
    fourth += d * d * d * d;
  }
  const double variance = second / (kDraws - 1);
  EXPECT_NEAR(mean, 0.0, 4.0 / std::sqrt(kDraws));
  EXPECT_NEAR(variance, 1.0, 4.0 * std::sqrt(2.0 / kDraws));
  EXPECT_NEAR(third / kDraws / std::pow(variance, 1.5), 0.0, 4.0 * std::sqrt(6.0 / kDraws));
  EXPECT_NEAR(fourth / kDraws / (variance * variance), 3.0, 4.0 * std::sqrt(24.0 / kDraws));
}

TEST(NormalSampler, ZigguratFollowsTheNormalDistributionFunction) {
  std::vector<double> draws = ZigguratDraws();
  std::sort(draws.begin(), draws.end());
  // Kolmogorov-Smirnov distance; 1.95 / sqrt(n) is the 0.1% critical value (1.4e-3 here). The
  // correct sampler gives 3.8e-4; a wedge accepted without its test gives 8e-4, so that
  // error is left to the moments and tails above and below.
  double distance = 0.0;
  for (int i = 0; i < kDraws; ++i) {
    const double cdf = NormalCdf(draws[i]);
    distance = std::max({distance, cdf - static_cast<double>(i) / kDraws, static_cast<double>(i + 1) / kDraws - cdf});
  }
  EXPECT_LT(distance, 1.95 / std::sqrt(kDraws));
  EXPECT_LT(draws.front(), -4.0) << "the lower tail is reached";
  EXPECT_GT(draws.back(), 4.0) << "the upper tail is reached";
}

TEST(NormalSampler, ZigguratTailsMatchTheNormals) {
  const std::vector<double> draws = ZigguratDraws();
  for (const double threshold : {0.5, 1.0, 2.0, 3.0, 3.6541528853610088, 4.0}) ExpectTwoSidedTail(draws, threshold);
  const auto negative = std::count_if(draws.begin(), draws.end(), [](double z) { return z < 0.0; });
  EXPECT_NEAR(static_cast<double>(negative) / kDraws, 0.5, 5.0 * 0.5 / std::sqrt(kDraws));
}

// The ziggurat's stream is part of what a result with sensing.normal_sampler = "ziggurat" means:
// these draws (core, wedge and tail ones) must not change from one Bristle version to the next.
TEST(NormalSampler, ZigguratStreamIsPinned) {
  const auto draw = [](std::uint32_t target) { return ZigguratNormalFromKey(ReadingKey(1, 2, 3, target)); };
  EXPECT_EQ(draw(0), -0x1.b7f7a11e21258p-4);
  EXPECT_EQ(draw(1), -0x1.0558966fecad4p+0);
  EXPECT_EQ(draw(2), -0x1.fc176fc5fb416p+0);  // a wedge draw: its key missed layer 188's core
  EXPECT_EQ(draw(3), -0x1.af0200699773fp-3);
  EXPECT_EQ(draw(4), 0x1.31e1599568b85p+0);
  EXPECT_EQ(draw(5), -0x1.05a122694ae9cp-5);
  EXPECT_EQ(draw(406), -0x1.df3cae194d88dp+1);  // a tail draw, beyond the base layer's edge
}

TEST(NormalSampler, BoxMullerStaysTheDefaultStream) {
  EXPECT_EQ(SensingDef{}.normal_sampler, NormalSampler::BoxMuller);
  SensingDef box_muller;
  box_muller.sigma = 0.1;
  SensingDef ziggurat = box_muller;
  ziggurat.normal_sampler = NormalSampler::Ziggurat;
  int differ = 0;
  for (std::uint32_t i = 0; i < 1000; ++i) {
    const std::uint64_t key = ReadingKey(3, 4, i, 5);
    EXPECT_EQ(NormalFromKey(key, NormalSampler::BoxMuller), NormalFromKey(key));
    EXPECT_EQ(NormalFromKey(key, NormalSampler::Ziggurat), ZigguratNormalFromKey(key));
    EXPECT_EQ(NoisyDistance(box_muller, 5.0, key, 14.0), 5.0 + 0.1 * NormalFromKey(key));
    EXPECT_EQ(NoisyDistance(ziggurat, 5.0, key, 14.0), 5.0 + 0.1 * ZigguratNormalFromKey(key));
    differ += NoisyDistance(box_muller, 5.0, key, 14.0) != NoisyDistance(ziggurat, 5.0, key, 14.0) ? 1 : 0;
  }
  EXPECT_EQ(differ, 1000) << "the two samplers are different streams";
}

TEST(NormalSampler, LogNormalNoiseUsesTheChosenSampler) {
  SensingDef sensing;
  sensing.noise = NoiseKind::LogNormal;
  sensing.sigma = 0.2;
  sensing.normal_sampler = NormalSampler::Ziggurat;
  const std::uint64_t key = ReadingKey(8, 1, 2, 3);
  EXPECT_EQ(NoisyDistance(sensing, 4.0, key, 14.0), 4.0 * std::exp(0.2 * ZigguratNormalFromKey(key)));
}

// The batch's vectorised clone (x86-64-v4 where the CPU has it), its baseline code and
// NoisyDistance reading by reading give the same bits, with and without a neighbour list,
// including the draws that leave the core (NaN in the first pass) and readings clamped at 0.
TEST(NormalSampler, BatchClonesMatchTheScalarReadingBitForBit) {
  constexpr std::size_t kRobots = 3001;
  std::vector<double> xs(kRobots);
  std::vector<double> ys(kRobots);
  for (std::size_t i = 0; i < kRobots; ++i) {
    xs[i] = 20.0 * UniformFromKey(Mix64(2 * i));
    ys[i] = 20.0 * UniformFromKey(Mix64(2 * i + 1));
  }
  SensingDef sensing;
  sensing.sigma = 0.7;
  sensing.normal_sampler = NormalSampler::Ziggurat;
  const std::uint64_t snap_key = Mix64(Mix64(17) ^ 4);
  std::vector<std::uint32_t> listed;
  for (std::uint32_t uid = 1; uid <= kRobots; uid += 3) listed.push_back(uid);
  int clamped = 0;
  int slow = 0;
  for (const std::size_t self : {std::size_t{0}, std::size_t{1500}, kRobots - 1}) {
    const std::uint32_t observer = static_cast<std::uint32_t>(self) + 1;
    const ziggurat::Batch batch{xs.data(),    ys.data(), xs[self], ys[self], snap_key, std::uint64_t{observer} << 32U,
                                sensing.sigma};
    for (const bool with_list : {false, true}) {
      std::vector<std::uint32_t> targets;
      if (with_list) {
        for (const std::uint32_t uid : listed) {
          if (uid != observer) targets.push_back(uid);
        }
      } else {
        for (std::uint32_t uid = 1; uid <= kRobots; ++uid) {
          if (uid != observer) targets.push_back(uid);
        }
      }
      const std::uint32_t* uids = with_list ? targets.data() : nullptr;
      std::vector<double> cloned(targets.size());
      std::vector<double> portable(targets.size());
      ziggurat::GaussianReadings(batch, uids, self, targets.size(), cloned.data());
      ziggurat::GaussianReadingsPortable(batch, uids, self, targets.size(), portable.data());
      for (std::size_t i = 0; i < targets.size(); ++i) {
        const std::uint32_t target = targets[i];
        const double truth = std::hypot(xs[target - 1] - xs[self], ys[target - 1] - ys[self]);
        const std::uint64_t key = Mix64(snap_key ^ ((std::uint64_t{observer} << 32U) | target));
        const double dx = xs[target - 1] - xs[self];
        const double dy = ys[target - 1] - ys[self];
        const double scalar = NoisyDistance(sensing, std::sqrt(dx * dx + dy * dy), key, 30.0);
        ASSERT_EQ(cloned[i], scalar) << "observer " << observer << " target " << target;
        ASSERT_EQ(portable[i], scalar) << "observer " << observer << " target " << target;
        clamped += scalar == 0.0 ? 1 : 0;
        slow += (key >> 12U) < ziggurat::kTables.accept[key & 0xFFU] ? 0 : 1;
        EXPECT_NEAR(scalar, std::max(0.0, truth), 6.0 * sensing.sigma);
      }
    }
  }
  EXPECT_GT(clamped, 0) << "some readings were clamped at 0";
  EXPECT_GT(slow, 20) << "some draws left the core and took the scalar pass";
}

}  // namespace
}  // namespace bristle
