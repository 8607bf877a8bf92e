// SPDX-License-Identifier: MIT
#include "bristle/behaviors/filter_params.h"

#include <cmath>
#include <string>

namespace bristle {

std::vector<ParamSpec> FilterParams() {
  return {
      {"filter", ParamType::Text, std::string("none"), 0, 0, FilterKindNames(),
       "distance filter on the search signal, beyond the paper: none (the paper's raw difference), median, hampel "
       "or alphabeta (its d-dot replaces the raw difference in the derivative tests); none keeps sigma-0 runs as they were"},
      {"filter_window", ParamType::Int, std::int64_t{9}, 1, 50, {},
       "median/hampel: readings kept (rounds); 9 measured best for A with the lag correction on the tuning seeds 1-20 "
       "(median, sigma 0.3: window 5 11/20, 9 17/20, 15 12/20); fresh seeds 1001-1040 do not confirm it (5 22/40, 9 "
       "28/40, 15 36/40)"},
      {"hampel_threshold", ParamType::Real, 3.0, 0.5, 20.0, {},
       "hampel: reject a reading more than this many scaled MADs (1.4826 * MAD ~ sigma) from the window median; 3 "
       "is the usual gate (0.3% of Gaussian readings rejected)"},
      {"alphabeta_alpha", ParamType::Real, 0.5, 0.01, 1.0, {},
       "alphabeta: position gain; 0.5 halves the reading noise while lagging a turn by about one round"},
      {"alphabeta_beta", ParamType::Real, 0.1, 0.001, 1.9, {},
       "alphabeta: velocity gain (per round); 0.1 cuts the d-dot noise about 12-fold against the raw difference "
       "(steady-state ratio 2 beta^2 / (alpha (4 - 2 alpha - beta)))"},
      {"filter_lag_correction", ParamType::Bool, true, 0, 0, {},
       "add the filter's lag (median: (window-1)/2 rounds, alphabeta: alpha/beta - 1) to correction_rounds: the "
       "filtered minimum is seen that many rounds late, so the robot has turned that much past the goal"},
  };
}

FilterConfig MakeFilterConfig(const Params& params) {
  FilterConfig config;
  config.kind = FilterKindFromName(params.Text("filter")).value_or(FilterKind::None);
  config.window = static_cast<int>(params.Int("filter_window"));
  config.hampel_threshold = params.Real("hampel_threshold");
  config.alpha = params.Real("alphabeta_alpha");
  config.beta = params.Real("alphabeta_beta");
  return config;
}

int FilterLagCorrection(const Params& params) {
  if (!params.Bool("filter_lag_correction")) return 0;
  return static_cast<int>(std::lround(FilterLagRounds(MakeFilterConfig(params))));
}

std::vector<ParamSpec> WithFilterParams(std::vector<ParamSpec> specs) {
  for (ParamSpec& spec : FilterParams()) specs.push_back(std::move(spec));
  return specs;
}

}  // namespace bristle
