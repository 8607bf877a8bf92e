// SPDX-License-Identifier: MIT
// Success criteria and metrics per algorithm: observers with the global view.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "bristle/api/params.h"
#include "bristle/engine/defs.h"
#include "bristle/engine/observer.h"

namespace bristle {

// Each takes the behavior's resolved `params` and the world definition; the registry
// (bristle/registry/registry.h) pairs them with their behaviors.

/// Paper III.A, rendezvous with a stationary leader (docs/behaviors.md).
std::unique_ptr<Evaluator> MakeRendezvousLeaderEvaluator(const Params& params, const WorldDef& def);
/// Paper III.B, follow the leader.
std::unique_ptr<Evaluator> MakeFollowLeaderEvaluator(const Params& params, const WorldDef& def);
/// Paper III.C, equidistant circular travel around the beacon `beacon` (default P).
std::unique_ptr<Evaluator> MakeCircleEvaluator(const Params& params, const WorldDef& def);
/// Paper III.D, center-of-mass rendezvous.
std::unique_ptr<Evaluator> MakeComRendezvousEvaluator(const Params& params, const WorldDef& def);

/// For behaviors without a criterion: contacts, path length (room units), controller counters and
/// bytes; Outcome::has_criterion is false, so success is "no criterion", never a pass.
std::unique_ptr<Evaluator> MakeGenericEvaluator();

/// "success at round N", "no success" or "no criterion", for the terminal and reports.
std::string OutcomeText(const Outcome& outcome);

/// The figure events each of those evaluators detects (what its Events() lists), for the registry.
std::vector<FigureEvent> RendezvousLeaderFigureEvents();
std::vector<FigureEvent> FollowLeaderFigureEvents();   ///< as RendezvousLeaderFigureEvents, for III.B
std::vector<FigureEvent> CircleFigureEvents();         ///< as RendezvousLeaderFigureEvents, for III.C
std::vector<FigureEvent> ComRendezvousFigureEvents();  ///< as RendezvousLeaderFigureEvents, for III.D

}  // namespace bristle
