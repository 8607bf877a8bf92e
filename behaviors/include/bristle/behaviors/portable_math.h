// SPDX-License-Identifier: MIT
// sin, cos, atan2 and log in single precision from + - * / and sqrt only, so that a behavior that needs them
// decides the same bits on the host (glibc) and on the Cortex-M0+ firmware (newlib), whose libm functions differ
// in the last bit. The basic operations are IEEE-rounded on both; these functions use nothing else. Accurate to a
// few float ulps (tests/behaviors/portable_math_test.cpp), which is all the leader tracker needs.
#pragma once

#include <cmath>
#include <numbers>

namespace bristle::portable {

/// sin(x) (x in radians, |x| below about 1e5).
float Sin(float x);
/// cos(x) (x in radians, |x| below about 1e5).
float Cos(float x);
/// atan2(y, x) in (-pi, pi] (radians); 0 for (0, 0).
float Atan2(float y, float x);
/// Natural logarithm of x > 0; -infinity for 0, NaN below.
float Log(float x);

}  // namespace bristle::portable
