// SPDX-License-Identifier: MIT
#include "bristle/engine/contacts.h"

#include <algorithm>

namespace bristle {

std::string_view WallName(WallSide side) {
  switch (side) {
    case WallSide::Left: return "left";
    case WallSide::Right: return "right";
    case WallSide::Bottom: return "bottom";
    case WallSide::Top: return "top";
  }
  return "unknown";
}

void ContactLog::Reset(std::size_t robots) {
  m_events.clear();
  m_per_robot.assign(robots, 0);
  m_robot_robot = 0;
  m_robot_wall = 0;
  m_open = 0;
}

std::size_t ContactLog::Begin(const ContactEvent& event) {
  m_events.push_back(event);
  if (event.kind == ContactKind::Robot) {
    ++m_robot_robot;
    if (event.b >= 1 && event.b <= m_per_robot.size()) ++m_per_robot[event.b - 1];
  } else {
    ++m_robot_wall;
  }
  if (event.a >= 1 && event.a <= m_per_robot.size()) ++m_per_robot[event.a - 1];
  ++m_open;
  return m_events.size() - 1;
}

void ContactLog::End(std::size_t index, std::int64_t round) {
  if (index >= m_events.size() || m_events[index].end_round >= 0) return;
  m_events[index].end_round = round;
  --m_open;
}

void ContactLog::Impulse(std::size_t index, double impulse) {
  if (index < m_events.size()) m_events[index].peak_impulse = std::max(m_events[index].peak_impulse, impulse);
}

}  // namespace bristle
