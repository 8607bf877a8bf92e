// SPDX-License-Identifier: MIT
#include "bristle/behaviors/portable_math.h"

#include <cstdint>
#include <limits>

namespace bristle::portable {
namespace {

constexpr float kHalfPi = std::numbers::pi_v<float> / 2.0F;
// pi/2 split in two (Cody and Waite): the first part has few enough bits that k * part is exact for the k used.
constexpr float kHalfPiHigh = 1.5703125F;
constexpr float kHalfPiLow = static_cast<float>(std::numbers::pi / 2.0 - 1.5703125);

// Taylor polynomials on [-pi/4, pi/4]: the first left-out terms are below 2e-9 there.
float SinKernel(float r) {
  const float r2 = r * r;
  return r * (1.0F + r2 * (-1.0F / 6.0F + r2 * (1.0F / 120.0F + r2 * (-1.0F / 5040.0F + r2 * (1.0F / 362880.0F)))));
}

float CosKernel(float r) {
  const float r2 = r * r;
  return 1.0F + r2 * (-0.5F +
                      r2 * (1.0F / 24.0F + r2 * (-1.0F / 720.0F + r2 * (1.0F / 40320.0F + r2 * (-1.0F / 3628800.0F)))));
}

// x = k * pi/2 + r with |r| <= pi/4 (a little more from rounding), and k mod 4.
float Reduce(float x, int& quadrant) {
  const float k = std::nearbyint(x / kHalfPi);
  quadrant = static_cast<int>(static_cast<std::int64_t>(k) & 3);
  return (x - k * kHalfPiHigh) - k * kHalfPiLow;
}

// atan(t) for 0 <= t <= 1: below tan(pi/12) a series, above it atan(t) = pi/6 + atan((t sqrt3 - 1) / (sqrt3 + t)).
float AtanUnit(float t) {
  constexpr float kSqrt3 = std::numbers::sqrt3_v<float>;
  constexpr float kTanPi12 = 2.0F - kSqrt3;
  float offset = 0.0F;
  if (t > kTanPi12) {
    t = (t * kSqrt3 - 1.0F) / (kSqrt3 + t);
    offset = std::numbers::pi_v<float> / 6.0F;
  }
  const float t2 = t * t;
  return offset +
         t * (1.0F + t2 * (-1.0F / 3.0F + t2 * (1.0F / 5.0F + t2 * (-1.0F / 7.0F + t2 * (1.0F / 9.0F - t2 / 11.0F)))));
}

// sin(x + shift * pi/2): the quadrant picks the kernel and the sign.
float ShiftedSin(float x, int shift) {
  int quadrant = 0;
  const float r = Reduce(x, quadrant);
  switch ((quadrant + shift) & 3) {
    case 0:
      return SinKernel(r);
    case 1:
      return CosKernel(r);
    case 2:
      return -SinKernel(r);
    default:
      return -CosKernel(r);
  }
}

}  // namespace

float Sin(float x) { return ShiftedSin(x, 0); }

float Cos(float x) { return ShiftedSin(x, 1); }

float Atan2(float y, float x) {
  const float ax = std::fabs(x);
  const float ay = std::fabs(y);
  if (ax == 0.0F && ay == 0.0F) return 0.0F;
  // The angle from the x axis in the first quadrant, then its quadrant.
  const float first = ay <= ax ? AtanUnit(ay / ax) : kHalfPi - AtanUnit(ax / ay);
  const float folded = x < 0.0F ? std::numbers::pi_v<float> - first : first;
  return y < 0.0F ? -folded : folded;
}

float Log(float x) {
  if (!(x > 0.0F)) return x == 0.0F ? -std::numeric_limits<float>::infinity() : std::numeric_limits<float>::quiet_NaN();
  if (x == std::numeric_limits<float>::infinity()) return x;
  int exponent = 0;
  float m = std::frexp(x, &exponent);  // exact: x = m * 2^exponent, 0.5 <= m < 1
  if (m < std::numbers::sqrt2_v<float> / 2.0F) {
    m *= 2.0F;
    --exponent;
  }
  // log m = 2 atanh(s), s = (m - 1) / (m + 1), |s| <= 0.172.
  const float s = (m - 1.0F) / (m + 1.0F);
  const float s2 = s * s;
  const float series = 2.0F * s * (1.0F + s2 * (1.0F / 3.0F + s2 * (1.0F / 5.0F + s2 * (1.0F / 7.0F + s2 / 9.0F))));
  return series + static_cast<float>(exponent) * std::numbers::ln2_v<float>;
}

}  // namespace bristle::portable
