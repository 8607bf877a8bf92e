// SPDX-License-Identifier: MIT
// circle's parameters (with the measurements behind each default) and the settings of one robot.
#include <algorithm>
#include <initializer_list>

#include "bristle/behaviors/circle.h"
#include "bristle/behaviors/filter_params.h"
#include "bristle/behaviors/variant.h"

namespace bristle {
namespace {

// Part 1 as the paper gives it: the variant, the beacon, the band and Eqns (5)-(7) (with robust's wider band).
std::vector<ParamSpec> BandRuleParams() {
  return {
      VariantParam(),
      {"beacon",
       ParamType::Text,
       std::string("P"),
       0,
       0,
       {},
       "name of the potential-field beacon at the circle's centre"},
      {"radius",
       ParamType::Real,
       3.0,
       0.1,
       100.0,
       {},
       "circle radius r (room units); 3 fits a 10 x 10 room with 2 units to spare"},
      {"band",
       ParamType::Real,
       0.5,
       0.01,
       100.0,
       {},
       "band width Delta of Eqns (5)-(7) (room units); the paper gives none: 0.5 = two diameters"},
      {"wide_band",
       ParamType::Real,
       1.0,
       0.0,
       100.0,
       {},
       "robust: band width used instead of `band` (room units; 0 = off); the paper widened Delta for noise and "
       "1.0 measured 92% in band at sigma 0 against 75% for 0.5"},
      {"inner_turn_deg",
       ParamType::Real,
       2.0,
       0.0,
       180.0,
       {},
       "(5): the slight right turn (degrees/round); 2 curves out over about 3 room units"},
      {"outer_fraction",
       ParamType::Real,
       0.5,
       0.05,
       1.0,
       {},
       "(7): turn radius r*(f+(1-f)k/(k+2)) after k crossings (6)->(7); f = 0.5 corrects hard at first, then eases to "
       "r"},
  };
}

// Part 1's robust changes: debouncing, the straight approach, the own noise estimate and the entry-turn rules.
std::vector<ParamSpec> RobustBandParams() {
  return {
      {"edge_debounce_rounds",
       ParamType::Int,
       std::int64_t{2},
       1,
       100,
       {},
       "robust: a zone change counts only when read this many rounds running (literal: 1); 2 filters single noisy "
       "flickers that the hard-turn rule would turn into 10-degree kicks"},
      {"outer_approach_rate",
       ParamType::Real,
       0.05,
       0.0,
       1.0,
       {},
       "robust: in (7), go straight while d_iP falls by at least this (room units/round; 0 = off), so a robot far "
       "outside does not loop forever on its tight left turn"},
      {"noise_estimate_rounds",
       ParamType::Int,
       std::int64_t{32},
       0,
       100000,
       {},
       "robust: the robot estimates its own reading noise sigma from the second differences of d_iP (a plain mean, "
       "then a running mean over about this many rounds; 0 = no estimate, and the two rules below act as noise-free); "
       "32 reads 0.04-0.06 at sigma 0.05 and under 0.005 at sigma 0"},
      {"approach_noise_margin",
       ParamType::Real,
       3.0,
       0.0,
       100.0,
       {},
       "robust: the straight approach tests d_iP's drop over the fewest rounds m in which m * outer_approach_rate "
       "stands this many estimated sigmas above the noise of two readings (0 = one round whatever the noise); the "
       "one-round test fired one round in four at sigma 0.05 and left robots orbiting outside the band"},
      {"edge_noise_margin",
       ParamType::Real,
       1.0,
       0.0,
       100.0,
       {},
       "robust: hysteresis at the band edges: leaving the zone in force takes a reading this many estimated sigmas "
       "past its edge (0 = none); 1 cut false excursions at sigma 0.05 from 68 to 8 a run, 2 kept robots in (7) too "
       "long"},
      {"hold_entry_turn",
       ParamType::Bool,
       true,
       0,
       0,
       {},
       "robust: a memory-rule-1 entry turn due in a round the robot stands (spacing or probe) is made in its next "
       "moving round instead of being lost with the stop (sigma 0.05: tuning seeds 1-20 18/20 with it, 7/20 without; "
       "fresh seeds 1001-1040 36/40 against 21/40)"},
      {"graze_rounds",
       ParamType::Int,
       std::int64_t{2},
       0,
       1000,
       {},
       "robust: an excursion out of the band of at most this many rounds is a graze, and memory rule 1's entry "
       "turn after it is no harder than the turning the robot did outside (0 = always the hard turn); a noisy "
       "graze of the outer edge otherwise kicks the robot 10 degrees outwards again (n 15, tuning seeds 1-60: 60/60 at "
       "sigma 0.01 and 58/60 at 0.05 with 2, against 59/60 and 54/60 with 0; 4 and more lose sigma-0 seeds). Fresh "
       "seeds 1001-1040 do not confirm the gain: 40/40 and 36/40 with 2, against 40/40 and 39/40 with 0 (paired p = "
       "0.37)"},
  };
}

// Part 2: when it starts, the probe that tells front from back, the link checks and the broadcast list.
std::vector<ParamSpec> PartTwoParams() {
  return {
      {"settle_rounds",
       ParamType::Int,
       std::int64_t{20},
       1,
       100000,
       {},
       "part 2 starts after all robots report in band this many rounds running; 20 rounds = a sixth of a lap"},
      {"probe_rounds",
       ParamType::Int,
       std::int64_t{5},
       1,
       1000,
       {},
       "rounds the probing robot stands to tell front from back; 5 rounds move the others 0.5, far above noise"},
      {"probe_min_change",
       ParamType::Real,
       0.1,
       0.0,
       100.0,
       {},
       "the neighbours' distance changes during a probe must differ by this (room units), else the probe is retried"},
      {"sanity_check",
       ParamType::Bool,
       true,
       0,
       0,
       {},
       "robust: drop neighbour links that are not mutual (or whose front/back disagree) and redo them (paper's "
       "results)"},
      {"geometry_check_rounds",
       ParamType::Int,
       std::int64_t{3},
       0,
       1000,
       {},
       "robust: redo links when this round's readings and lists contradict them (the nearest robot is not a "
       "link, or both links lie on one side) this many rounds running (literal and 0: off); links found while "
       "the circle forms stay mutual and oriented after robots reorder, which the sanity check cannot see "
       "(sigma 0, n 15: tuning seeds 1-20 20/20 against 17/20 without it; fresh seeds 1001-1040 38/40 against 26/40); 3 "
       "rounds ride out a single odd reading"},
      {"list_entries",
       ParamType::Int,
       std::int64_t{4},
       2,
       14,
       {},
       "nearest robots listed per part-2 broadcast (4 bytes each, capped by the radio); 4 covers both neighbours "
       "twice"},
  };
}

// The groups one after another, in the order given (the order `bristle list` shows).
std::vector<ParamSpec> Joined(std::initializer_list<std::vector<ParamSpec>> groups) {
  std::vector<ParamSpec> all;
  for (const std::vector<ParamSpec>& group : groups) all.insert(all.end(), group.begin(), group.end());
  return all;
}

}  // namespace

std::vector<ParamSpec> CircleParams() {
  return WithFilterParams(Joined({BandRuleParams(), RobustBandParams(), PartTwoParams()}));
}

CircleConfig MakeCircleConfig(const ControllerContext& context, const Params& params) {
  CircleConfig config;
  config.beacon = params.Text("beacon");
  config.radius = params.Real("radius");
  const double wide = RobustAmount(params, "wide_band");
  config.band = wide > 0.0 ? wide : params.Real("band");
  config.speed = context.limits.max_step;
  config.max_turn = context.limits.max_turn;
  config.inner_turn = std::min(DegreesToRadians(params.Real("inner_turn_deg")), context.limits.max_turn);
  config.outer_fraction = params.Real("outer_fraction");
  config.debounce_rounds = IsRobust(params) ? static_cast<int>(params.Int("edge_debounce_rounds")) : 1;
  config.approach_rate = RobustAmount(params, "outer_approach_rate");
  config.noise_rounds = IsRobust(params) ? static_cast<int>(params.Int("noise_estimate_rounds")) : 0;
  config.approach_margin = RobustAmount(params, "approach_noise_margin");
  config.edge_margin = RobustAmount(params, "edge_noise_margin");
  config.hold_entry_turn = RobustFlag(params, "hold_entry_turn");
  config.graze_rounds = IsRobust(params) ? static_cast<int>(params.Int("graze_rounds")) : 0;
  config.settle_rounds = static_cast<int>(params.Int("settle_rounds"));
  config.probe_rounds = static_cast<int>(params.Int("probe_rounds"));
  config.probe_min_change = params.Real("probe_min_change");
  config.sanity_check = RobustFlag(params, "sanity_check");
  config.geometry_rounds = IsRobust(params) ? static_cast<int>(params.Int("geometry_check_rounds")) : 0;
  config.filter = MakeFilterConfig(params);
  config.list_entries = static_cast<std::size_t>(params.Int("list_entries"));
  config.max_bytes = context.max_message_bytes;
  return config;
}

}  // namespace bristle
