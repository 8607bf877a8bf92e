// SPDX-License-Identifier: MIT
// The literal/robust switch every paper behavior takes. A robust change is its own
// parameter and only takes effect in the robust variant, so `variant = "literal"` is
// the paper's text and `variant = "robust"` with one change switched off isolates it.
#pragma once

#include <string>

#include "bristle/api/params.h"

namespace bristle {

/// The `variant` parameter: literal (the paper's rules as written) or robust (default).
ParamSpec VariantParam();

/// True when the resolved parameters select the robust variant.
bool IsRobust(const Params& params);

/// A robust Bool switch: its value in the robust variant, false in the literal one.
bool RobustFlag(const Params& params, const std::string& name);

/// A robust Real amount: its value in the robust variant, 0 (off) in the literal one.
double RobustAmount(const Params& params, const std::string& name);

/// Degrees to radians.
inline constexpr double DegreesToRadians(double degrees) { return degrees * 0.017453292519943295; }

}  // namespace bristle
