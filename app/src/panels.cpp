// SPDX-License-Identifier: MIT
#include "panels.h"

#include <fmt/format.h>
#include <algorithm>

namespace bristle::app {
namespace {

// "first_close", "first_close + 5" or "first_close - 10"; with the event's round when known:
// "first_close (341) - 10".
std::string EventText(const PanelSpec& spec, std::optional<std::int64_t> event_round) {
  std::string text = spec.event;
  if (event_round && spec.offset != 0) text += fmt::format(" ({})", *event_round);
  if (spec.offset != 0) text += fmt::format(" {} {}", spec.offset > 0 ? '+' : '-', std::abs(spec.offset));
  return text;
}

// The caption under a panel: the event, its round and the round shown, or why it was not reached and
// what is shown instead (the end). Never a round the panel does not show.
std::string Caption(const PanelSpec& spec, std::optional<std::int64_t> event_round, std::optional<std::int64_t> shown,
                    std::optional<std::int64_t> end_round) {
  const std::string ended = end_round ? fmt::format("run ended at round {}; end shown", *end_round) : "end shown";
  if (spec.kind == PanelSpec::Kind::Round) {
    return shown ? fmt::format("round {}", *shown) : fmt::format("round {}: not reached ({})", spec.round, ended);
  }
  const std::string event = EventText(spec, event_round);
  if (shown) return fmt::format("{}: round {}", event, *shown);
  if (!event_round) return fmt::format("{}: not reached ({})", event, ended);
  if (*event_round + spec.offset < 0) return fmt::format("{}: not reached (before the start; {})", event, ended);
  return fmt::format("{}: not reached ({})", event, ended);
}

}  // namespace

PanelRecorder::PanelRecorder(const Scenario& scenario, const Evaluator& evaluator, bool keep_scenes)
    : m_panels(scenario.render.panels),
      m_events(PanelEventsOf(scenario.behavior)),
      m_evaluator(evaluator),
      m_keepScenes(keep_scenes),
      m_contacts(scenario.render.contact_rings),
      m_trails(keep_scenes ? scenario.render.trail : 0),
      m_scenes(m_panels.size()),
      m_shown(m_panels.size()) {
  for (const PanelSpec& panel : m_panels) {
    m_wantSuccess = m_wantSuccess || panel.kind == PanelSpec::Kind::Success;
    if (panel.kind != PanelSpec::Kind::Round) m_lead = std::max(m_lead, -panel.offset);
  }
}

void PanelRecorder::OnStart(const World& world) {
  if (m_keepScenes) m_trails.Record(world.Robots());
  Capture(world, true);
}

void PanelRecorder::OnRound(const World& world) {
  if (m_keepScenes) m_trails.Record(world.Robots());
  // Success is asked for only when a panel names it: Result() computes every metric.
  if (m_wantSuccess && !m_successRound && m_evaluator.Result().success) m_successRound = world.Round();
  Capture(world, true);
}

void PanelRecorder::OnFinish(const World& world) {
  m_endRound = world.Round();
  // The last round's scene is already in m_recent; "end" and "end-N" panels are taken now.
  Capture(world, false);
  // A panel not reached shows the end, and its caption says so.
  const bool missing = std::any_of(m_shown.begin(), m_shown.end(), [](const auto& shown) { return !shown; });
  if (m_keepScenes && missing) m_final = render::SceneFromWorld(world, &m_trails, m_contacts);
  m_recent.clear();
}

std::optional<std::int64_t> PanelRecorder::EventRound(std::size_t i) const {
  const PanelSpec& panel = m_panels[i];
  switch (panel.kind) {
    case PanelSpec::Kind::Round:
      return panel.round;
    case PanelSpec::Kind::Start:
      return 0;
    case PanelSpec::Kind::End:
      return m_endRound;
    case PanelSpec::Kind::Success:
      return m_successRound;
    case PanelSpec::Kind::Event:
      return m_evaluator.EventRound(panel.event);
  }
  return std::nullopt;
}

void PanelRecorder::Capture(const World& world, bool record) {
  const std::int64_t round = world.Round();
  std::optional<render::Scene> now;
  auto current = [&]() -> const render::Scene& {
    if (!now) now = render::SceneFromWorld(world, &m_trails, m_contacts);
    return *now;
  };
  if (record && m_keepScenes && m_lead > 0) {
    m_recent.push_back(current());
    while (static_cast<std::int64_t>(m_recent.size()) > m_lead + 1) m_recent.pop_front();
  }
  for (std::size_t i = 0; i < m_panels.size(); ++i) {
    if (m_shown[i]) continue;
    const auto event = EventRound(i);
    if (!event) continue;
    const std::int64_t target = *event + (m_panels[i].kind == PanelSpec::Kind::Round ? 0 : m_panels[i].offset);
    if (target < 0 || target > round) continue;  // not yet, or never (before the start)
    if (!m_keepScenes) {
      m_shown[i] = target;
    } else if (target == round) {
      m_scenes[i] = current();
      m_shown[i] = target;
    } else {
      // An "event-N" panel: the scene N rounds back. Evaluators report events the round they happen,
      // so it is among the m_lead + 1 kept.
      const auto kept = std::find_if(m_recent.begin(), m_recent.end(),
                                     [target](const render::Scene& scene) { return scene.round == target; });
      if (kept == m_recent.end()) continue;
      m_scenes[i] = *kept;
      m_shown[i] = target;
    }
  }
}

std::vector<PanelResult> PanelRecorder::Results() const {
  std::vector<PanelResult> results;
  for (std::size_t i = 0; i < m_panels.size(); ++i) {
    PanelResult result;
    result.label = std::string(1, static_cast<char>('a' + i));
    result.spec = m_panels[i];
    const bool fixed = m_panels[i].kind == PanelSpec::Kind::Round;
    if (!fixed) result.event_round = EventRound(i);
    result.round = m_shown[i];
    result.caption = Caption(m_panels[i], result.event_round, result.round, m_endRound);
    for (const FigureEvent& event : m_events) {
      if (!fixed && event.name == m_panels[i].event) result.description = event.doc;
    }
    results.push_back(std::move(result));
  }
  return results;
}

render::Image PanelRecorder::Compose(const render::FrameStyle& style) const {
  render::Renderer renderer;
  std::vector<render::Image> images;
  render::FigureOptions options;
  options.columns = m_panels.size() > 4 ? 4 : 0;
  options.background = style.palette.background;
  options.text = style.palette.text;
  const std::vector<PanelResult> results = Results();
  for (std::size_t i = 0; i < m_panels.size(); ++i) {
    images.push_back(renderer.Render(m_scenes[i] ? *m_scenes[i] : *m_final, style));
    options.captions.push_back(results[i].caption);
  }
  return render::ComposeFigure(images, options);
}

nlohmann::json PanelsJson(const std::vector<PanelResult>& panels) {
  nlohmann::json list = nlohmann::json::array();
  const auto number = [](const std::optional<std::int64_t>& value) {
    return value ? nlohmann::json(*value) : nlohmann::json();
  };
  for (const PanelResult& panel : panels) {
    const bool fixed = panel.spec.kind == PanelSpec::Kind::Round;
    list.push_back({
        {"label", panel.label},
        {"event", fixed ? nlohmann::json() : nlohmann::json(panel.spec.event)},
        {"offset", fixed ? 0 : panel.spec.offset},
        {"event_round", number(panel.event_round)},
        {"round", number(panel.round)},
        {"reached", panel.round.has_value()},
        {"caption", panel.caption},
        {"description", panel.description},
    });
  }
  return list;
}

}  // namespace bristle::app
