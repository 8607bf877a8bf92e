// SPDX-License-Identifier: MIT
// Success criteria and metrics per algorithm: observers with the global view.
#pragma once

#include <memory>
#include <string_view>
#include <vector>

#include "bristle/api/params.h"
#include "bristle/engine/defs.h"
#include "bristle/engine/observer.h"

namespace bristle {

/// The evaluator for `behavior` (its resolved `params` and the world definition), or a
/// generic one (contacts and bytes only, never "success") for behaviors without a criterion.
std::unique_ptr<Evaluator> MakeEvaluator(std::string_view behavior, const Params& params, const WorldDef& def);

/// The figure events the evaluator of `behavior` detects (what its Events() lists); empty for a
/// behavior without one. Panels may also name "start", "end" and "success", which every run has.
std::vector<FigureEvent> FigureEventsOf(std::string_view behavior);

}  // namespace bristle
