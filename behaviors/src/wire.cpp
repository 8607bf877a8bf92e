// SPDX-License-Identifier: MIT
#include "bristle/behaviors/wire.h"

#include <algorithm>
#include <cmath>

namespace bristle {

std::uint16_t QuantizeDistance(double distance) {
  if (!std::isfinite(distance)) return distance > 0.0 ? std::uint16_t{65535} : std::uint16_t{0};
  const double quanta = std::round(distance / kDistanceQuantum);
  return static_cast<std::uint16_t>(std::clamp(quanta, 0.0, 65535.0));
}

double DequantizeDistance(std::uint16_t quanta) { return static_cast<double>(quanta) * kDistanceQuantum; }

PayloadWriter::PayloadWriter(WireKind kind, std::size_t cap) : m_cap(std::min(cap, kMaxPayloadBytes)) {
  Put(static_cast<std::uint8_t>(kind));
}

PayloadReader::PayloadReader(const Message& message, WireKind kind) : m_message(message) {
  const std::optional<std::uint8_t> first = message.Read<std::uint8_t>(0);
  m_ok = first.has_value() && *first == static_cast<std::uint8_t>(kind);
}

}  // namespace bristle
