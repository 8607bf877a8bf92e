// SPDX-License-Identifier: MIT
#include "bristle/api/static_perception.h"

#include <iterator>
#include <stdexcept>

namespace bristle {

Uid StaticPerception::NeighborAt(std::size_t i) const {
  if (i >= distances.size()) throw std::out_of_range("StaticPerception::NeighborAt: index past NeighborCount()");
  return std::next(distances.begin(), static_cast<std::ptrdiff_t>(i))->first;
}

std::optional<double> StaticPerception::Distance(Uid target) const {
  const auto it = distances.find(target);
  if (it == distances.end()) return std::nullopt;
  return it->second;
}

std::optional<double> StaticPerception::BeaconDistance(std::string_view name) const {
  const auto it = beacons.find(name);
  if (it == beacons.end()) return std::nullopt;
  return it->second;
}

}  // namespace bristle
