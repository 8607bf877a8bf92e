// SPDX-License-Identifier: MIT
// Compact radio payloads shared by the paper's behaviors. Every payload starts with a
// one-byte kind so that a robot ignores a message of another behavior; distances travel
// as quantized uint16 so that neighbour lists fit the radio cap.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

#include "bristle/api/controller.h"

namespace bristle {

/// First payload byte of each behavior's messages.
enum class WireKind : std::uint8_t {
  Rendezvous = 0xA1,  ///< rendezvous_leader: stopped flag
  Follow = 0xB1,      ///< follow_leader: close flag, hop count, parent, leader's motion
  Circle = 0xC1,      ///< circle: band/part-2 flags, neighbours, nearest-robot list
  Centroid = 0xD1,    ///< com_rendezvous: stopped flag, D_i
};

/// Quantum of a distance sent as uint16 (room units); the largest sendable distance is 65535 quanta (64 room units).
inline constexpr double kDistanceQuantum = 1.0 / 1024.0;

/// A distance as a uint16 count of kDistanceQuantum (clamped to 0 .. 65535).
std::uint16_t QuantizeDistance(double distance);

/// The distance a QuantizeDistance value stands for (room units).
double DequantizeDistance(std::uint16_t quanta);

/// Builds one payload and refuses, loudly, to exceed the scenario's radio cap.
class PayloadWriter {
 public:
  /// Starts a payload of `kind` that may hold at most `cap` bytes (cap <= kMaxPayloadBytes).
  PayloadWriter(WireKind kind, std::size_t cap);
  /// Appends a value; throws std::length_error when the payload would exceed the cap.
  template <class T>
  PayloadWriter& Put(const T& value) {
    if (m_message.size + sizeof(T) > m_cap || !m_message.Append(value)) {
      throw std::length_error("behavior payload needs more than the radio cap of " + std::to_string(m_cap) +
                              " bytes");
    }
    return *this;
  }
  /// Bytes written so far, including the kind byte.
  std::size_t Size() const { return m_message.size; }
  /// The finished message (the engine fills in the sender).
  const Message& Finish() const { return m_message; }

 private:
  Message m_message;
  std::size_t m_cap;
};

/// Reads a payload field by field; every read after the first failed one also fails.
class PayloadReader {
 public:
  /// Reads `message`; Valid() is false unless its first byte is `kind`.
  PayloadReader(const Message& message, WireKind kind);
  /// The next value, or nullopt when the payload is shorter (a truncated or foreign message).
  template <class T>
  std::optional<T> Get() {
    if (!m_ok) return std::nullopt;
    const std::optional<T> value = m_message.Read<T>(m_offset);
    if (!value) {
      m_ok = false;
      return std::nullopt;
    }
    m_offset += sizeof(T);
    return value;
  }
  /// True while the kind matched and every read so far succeeded.
  bool Valid() const { return m_ok; }

 private:
  const Message& m_message;
  std::size_t m_offset = 1;
  bool m_ok = false;
};

}  // namespace bristle
