// SPDX-License-Identifier: MIT
// The radio (paper II.B): every robot's Communicate, this round's broadcasts in sender order,
// and their delivery lists (range, loss, dead radios).
#include <algorithm>
#include <string>

#include "world_impl.h"

namespace bristle {

void World::Impl::Communicate() {
  ForRobots([&](std::size_t part, std::size_t begin, std::size_t end) {
    Senses& senses = *part_senses[part];
    for (std::size_t i = begin; i < end; ++i) {
      senses.Aim(i, false);
      outgoing[i] = controllers[i]->Communicate(senses);
      if (outgoing[i] && outgoing[i]->size > def.radio.max_bytes) {
        throw ControllerError(static_cast<Uid>(i + 1), round,
                              "broadcast of " + std::to_string(outgoing[i]->size) +
                                  " bytes exceeds radio.max_bytes = " + std::to_string(def.radio.max_bytes));
      }
    }
  });
  MergeReadings();
  messages.clear();
  std::fill(message_of.begin(), message_of.end(), -1);
  for (std::size_t i = 0; i < count; ++i) {
    states[i].message_bytes = 0;
    if (!outgoing[i] || RadioDead(i)) continue;  // a dead radio: the robot does not know; nothing goes on the air
    Message& message = *outgoing[i];
    message.sender = static_cast<Uid>(i + 1);
    message_of[i] = static_cast<std::int32_t>(messages.size());
    messages.push_back(message);
    states[i].message_bytes = message.size;
    bytes_sent[i] += message.size;
  }
  if (inbox_lists) BuildInboxes();
}

// Fills the CSR of delivered messages: within radio range (grid), not lost, to live radios.
void World::Impl::BuildInboxes() {
  const double range = def.radio.range;
  // With the sensing range equal to the radio's, no neighbour cap and the snapshot taken this
  // round, a robot's neighbour list holds exactly the robots within radio range (the same
  // positions and the same test, in ascending UID), so delivery walks it instead of querying a
  // second grid and sorting: the radio grid was a third of the engine's round in dense rooms.
  const bool from_neighbors = range > 0.0 && neighbor_lists && def.sensing.range == range &&
                              def.sensing.max_neighbors == 0 && snap_round == round;
  message_sender.clear();
  for (const Message& m : messages) message_sender.push_back(m.sender - 1);
  if (range > 0.0 && !from_neighbors) {
    message_x.clear();
    message_y.clear();
    for (const std::uint32_t sender : message_sender) {
      message_x.push_back(xs[sender]);
      message_y.push_back(ys[sender]);
    }
    radio_grid.Build(message_x, message_y);
  }
  ClearParts();
  std::vector<std::uint32_t>& counts = csr_counts;
  ForRobots([&](std::size_t part, std::size_t begin, std::size_t end) {
    std::vector<std::uint32_t>& items = part_items[part];
    for (std::size_t i = begin; i < end; ++i) {
      const std::size_t first = items.size();
      // Delivery of message k; within range when the sender's position (sender_x, sender_y) is.
      auto deliver_from = [&](std::uint32_t k, double sender_x, double sender_y) {
        const std::size_t sender = message_sender[k];
        if (sender == i) return;
        if (range > 0.0) {
          const double dx = sender_x - xs[i];
          const double dy = sender_y - ys[i];
          if (dx * dx + dy * dy > range * range) return;
        }
        if (def.radio.loss > 0.0) {
          const std::uint64_t key =
              ReadingKey(def.seed, round, static_cast<std::uint32_t>(sender + 1), static_cast<std::uint32_t>(i + 1));
          if (UniformFromKey(StreamKey(key, KeyStream::RadioLoss)) < def.radio.loss) return;
        }
        items.push_back(k);
      };
      auto deliver = [&](std::uint32_t k) {
        const std::size_t sender = message_sender[k];
        deliver_from(k, xs[sender], ys[sender]);
      };
      if (!RadioDead(i)) {
        if (from_neighbors) {
          // Ascending UIDs give ascending message indices: no sort needed.
          for (std::uint32_t n = neighbor_start[i]; n < neighbor_start[i + 1]; ++n) {
            const std::int32_t k = message_of[neighbor_uids[n] - 1];
            if (k >= 0) deliver(static_cast<std::uint32_t>(k));
          }
        } else if (range > 0.0) {
          radio_grid.ForEachNear(xs[i], ys[i], range, deliver_from);
          // Message indices ascend with sender UID, so sorting them gives delivery in sender order.
          std::sort(items.begin() + static_cast<std::ptrdiff_t>(first), items.end());
        } else {
          for (std::uint32_t k = 0; k < messages.size(); ++k) deliver(k);
        }
      }
      counts[i] = static_cast<std::uint32_t>(items.size() - first);
    }
  });
  Concatenate(part_items, counts, inbox_start, inbox_items);
}

}  // namespace bristle
