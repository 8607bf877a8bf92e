// SPDX-License-Identifier: MIT
// Figure panels of a run (render.panels): each a fixed round or an event its evaluator detects,
// shifted by a number of rounds; the scenes they show, their rounds and their captions.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "bristle/engine/observer.h"
#include "bristle/render/render.h"
#include "bristle/scenarios/scenario.h"

namespace bristle::app {

/// One panel after the run: when its event happened, the round it shows, and what its caption says.
struct PanelResult {
  std::string label;  ///< "a", "b", ...
  PanelSpec spec;     ///< the panel as the scenario gives it
  std::optional<std::int64_t>
      event_round;                    ///< the round the event happened (Round panels: their round); nullopt if never
  std::optional<std::int64_t> round;  ///< the round shown, event_round + offset; nullopt when not reached
  std::string caption;                ///< text under the panel in figure.png, such as "first_close: round 341"
  std::string description;            ///< what holds at the event (its FigureEvent doc); empty for a Round panel
};

/// Follows a run and resolves its panels; with `keep_scenes` it also keeps the scene each panel shows
/// (the last kMaxPanelLead scenes are kept only as far back as the scenario's "event-N" panels need).
class PanelRecorder final : public Observer {
 public:
  /// Watches for `scenario`'s render.panels using the events `evaluator` reports (add it after the evaluator).
  PanelRecorder(const Scenario& scenario, const Evaluator& evaluator, bool keep_scenes);
  void OnStart(const World& world) override;
  void OnRound(const World& world) override;
  void OnFinish(const World& world) override;

  /// The panels in order, resolved (final after OnFinish).
  std::vector<PanelResult> Results() const;
  /// The figure: the kept scenes side by side with "(a) caption" under each (needs keep_scenes).
  render::Image Compose(const render::FrameStyle& style) const;

 private:
  std::optional<std::int64_t> EventRound(std::size_t i) const;
  // Takes the scene of every panel whose round has come (from m_recent for "event-N"); `record`
  // first adds this round's scene to m_recent.
  void Capture(const World& world, bool record);

  std::vector<PanelSpec> m_panels;
  std::vector<FigureEvent> m_events;
  const Evaluator& m_evaluator;
  bool m_keepScenes;
  bool m_contacts;          // scenes hold the touching points (render.contact_rings)
  std::int64_t m_lead = 0;  // rounds of recent scenes kept for "event-N" panels
  render::TrailBuffer m_trails;
  std::deque<render::Scene> m_recent;  // the last m_lead + 1 scenes, oldest first (keep_scenes only)
  std::vector<std::optional<render::Scene>> m_scenes;
  std::vector<std::optional<std::int64_t>> m_shown;  // round each panel's scene shows, once taken
  std::optional<render::Scene> m_final;              // shown by a panel that was not reached
  std::optional<std::int64_t> m_successRound;        // the round success was first reported
  std::optional<std::int64_t> m_endRound;            // the last round, after OnFinish
  bool m_wantSuccess = false;
};

/// summary.json's "panels": label, event (null for a round), offset, event_round, round (null when not
/// reached), reached, caption, description.
nlohmann::json PanelsJson(const std::vector<PanelResult>& panels);

}  // namespace bristle::app
