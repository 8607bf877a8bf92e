// SPDX-License-Identifier: MIT
#include <stdexcept>

#include "bristle/viewer/viewer.h"

namespace bristle {

ViewerRecorder::ViewerRecorder(ViewerOptions options) : m_options(std::move(options)) {}

void ViewerRecorder::Prepare(World& world) const {
  if (m_options.readings) world.RecordReadings(true);
}

void ViewerRecorder::OnStart(const World& world) { Record(world); }

void ViewerRecorder::OnRound(const World& world) { Record(world); }

void ViewerRecorder::Record(const World& world) {
  if (!m_trace) m_trace.emplace(world.Def(), world.Robots().size(), m_options);
  // Events are kept in the order they began, so the new ones are the tail past what was seen.
  const std::span<const ContactEvent> events = world.Contacts().Events();
  m_begun.clear();
  for (; m_contactsSeen < events.size(); ++m_contactsSeen) {
    const ContactEvent& event = events[m_contactsSeen];
    m_begun.push_back({event.a, event.kind == ContactKind::Robot ? event.b : 0, event.wall});
  }
  m_trace->AddRound(world.Round(), world.Robots(), m_begun, world.LastMessages(), world.LastReadings());
}

void ViewerRecorder::WriteViewer(const std::filesystem::path& path) const { Trace().WriteHtml(path); }

const ViewerTrace& ViewerRecorder::Trace() const {
  if (!m_trace) throw std::logic_error("viewer: no round recorded yet (attach the recorder before the run)");
  return *m_trace;
}

}  // namespace bristle
