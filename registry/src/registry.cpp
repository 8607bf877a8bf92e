// SPDX-License-Identifier: MIT
// The registry's storage: the shipped entries, then whatever a program adds before it runs.
#include "bristle/registry/registry.h"

#include <mutex>
#include <set>
#include <utility>

#include "bristle/metrics/evaluators.h"

namespace bristle {
namespace {

// A deque keeps references to its elements valid as entries are appended (world factories hold them).
std::deque<BehaviorEntry>& Table() {
  static std::deque<BehaviorEntry> table = [] {
    std::deque<BehaviorEntry> shipped;
    for (BehaviorEntry& entry : ShippedEntries()) shipped.push_back(std::move(entry));
    return shipped;
  }();
  return table;
}

std::mutex& AddMutex() {
  static std::mutex mutex;
  return mutex;
}

}  // namespace

const std::deque<BehaviorEntry>& RegisteredBehaviors() { return Table(); }

const BehaviorEntry* FindRegistered(std::string_view name) {
  for (const BehaviorEntry& entry : Table()) {
    if (entry.info.name == name) return &entry;
  }
  return nullptr;
}

void AddBehaviors(std::vector<BehaviorEntry> entries) {
  const std::lock_guard lock(AddMutex());
  std::set<std::string, std::less<>> added;
  for (const BehaviorEntry& entry : entries) {
    const std::string& name = entry.info.name;
    if (name.empty()) throw RegistryError("a behavior added to the registry has an empty name");
    if (const BehaviorEntry* taken = FindRegistered(name); taken != nullptr) {
      const bool shipped = FindBehavior(name) != nullptr;
      throw RegistryError(
          "behavior '" + name + "' is already registered" +
          (shipped ? " (a behavior shipped with Bristle: " + taken->info.summary + ")" : std::string()) +
          "; give the added behavior another name");
    }
    if (!added.insert(name).second) throw RegistryError("behavior '" + name + "' is added twice");
    if (!entry.info.make) throw RegistryError("behavior '" + name + "' has no controller factory (BehaviorInfo::make)");
  }
  for (BehaviorEntry& entry : entries) Table().push_back(std::move(entry));
}

void AddBehaviors(const std::vector<BehaviorInfo>& behaviors) {
  std::vector<BehaviorEntry> entries;
  for (const BehaviorInfo& info : behaviors) entries.push_back(BehaviorEntry{info, {}, {}, {}, {}});
  AddBehaviors(std::move(entries));
}

std::unique_ptr<Evaluator> MakeEvaluator(std::string_view behavior, const Params& params, const WorldDef& def) {
  const BehaviorEntry* entry = FindRegistered(behavior);
  if (entry == nullptr || !entry->evaluator) return MakeGenericEvaluator();
  return entry->evaluator(params, def);
}

std::vector<FigureEvent> FigureEventsOf(std::string_view behavior) {
  const BehaviorEntry* entry = FindRegistered(behavior);
  return entry != nullptr ? entry->figure_events : std::vector<FigureEvent>{};
}

}  // namespace bristle
