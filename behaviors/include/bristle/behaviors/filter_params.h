// SPDX-License-Identifier: MIT
// The `filter` parameter family shared by the paper behaviors: which distance filter
// (bristle/api/filters.h) a robot runs on its search signal, and its tuning. It is an
// extension beyond the paper (its future work), so it applies in both variants and
// defaults to none, which leaves every behavior exactly as before.
#pragma once

#include <vector>

#include "bristle/api/filters.h"
#include "bristle/api/params.h"

namespace bristle {

/// `filter`, `filter_window`, `hampel_threshold`, `alphabeta_alpha`, `alphabeta_beta`, `filter_lag_correction`.
std::vector<ParamSpec> FilterParams();

/// The filter tuning chosen by resolved `params` (which must include FilterParams()).
FilterConfig MakeFilterConfig(const Params& params);

/// Extra correction rounds that undo the filter's lag (rounds of full opposite turn, each
/// undoing one round's turn): round(FilterLagRounds) when filter_lag_correction is on, else 0.
int FilterLagCorrection(const Params& params);

/// Appends FilterParams() to `specs` and returns it.
std::vector<ParamSpec> WithFilterParams(std::vector<ParamSpec> specs);

}  // namespace bristle
