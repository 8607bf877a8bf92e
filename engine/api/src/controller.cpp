// SPDX-License-Identifier: MIT
#include "bristle/api/controller.h"

#include <array>

namespace bristle {
namespace {
// Indexed by Status; these words are the trace.csv vocabulary.
constexpr std::array<std::string_view, kStatusCount> kStatusNames = {
    "searching", "leader", "close", "on_circle", "aware", "unaware", "stopped", "scripted"};
}  // namespace

std::string_view StatusName(Status status) {
  const auto index = static_cast<std::size_t>(status);
  return index < kStatusNames.size() ? kStatusNames[index] : std::string_view("unknown");
}

std::optional<Status> StatusFromName(std::string_view name) {
  for (std::size_t i = 0; i < kStatusNames.size(); ++i) {
    if (kStatusNames[i] == name) return static_cast<Status>(i);
  }
  return std::nullopt;
}

}  // namespace bristle
