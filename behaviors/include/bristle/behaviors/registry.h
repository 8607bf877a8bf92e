// SPDX-License-Identifier: MIT
// The behavior registry: an explicit table of every behavior, by name.
#pragma once

#include <functional>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "bristle/api/controller.h"
#include "bristle/api/params.h"

namespace bristle {

/// A behavior: its name, what it does, its parameters, and how to build one robot's controller.
struct BehaviorInfo {
  std::string name;                 ///< scenario behavior.name
  std::string summary;              ///< one line for `bristle list`
  std::vector<ParamSpec> params;    ///< accepted behavior.params, with defaults
  /// Builds the controller for one robot from resolved parameters.
  std::function<std::unique_ptr<Controller>(const ControllerContext&, const Params&)> make;
};

/// Every registered behavior, in a fixed order.
std::span<const BehaviorInfo> Behaviors();

/// The behavior called `name`, or nullptr.
const BehaviorInfo* FindBehavior(std::string_view name);

}  // namespace bristle
