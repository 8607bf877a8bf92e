// SPDX-License-Identifier: MIT
// bench_budget_compute SCENARIO [key=value ...]: runs the scenario with every controller call
// metered and prints one JSON line: calls, instructions (perf_event_open when the kernel allows
// user-space counting; otherwise run it under callgrind, see scripts/budget/compute.sh, which
// toggles collection here so only controller work is counted) and the heap a call allocates.
// Sensor calls inside a controller call are excluded: they are the simulator's work.
#include <linux/perf_event.h>
#include <malloc.h>
#include <sys/ioctl.h>
#include <sys/syscall.h>
#include <unistd.h>
#include <valgrind/callgrind.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <iostream>
#include <new>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bristle/studies/budget.h"
#include "bristle/scenarios/scenario.h"

namespace {

// Heap bytes live while metering is on: the scratch a controller call allocates beyond its state.
thread_local bool t_metering = false;
std::int64_t g_live = 0;
std::int64_t g_callStart = 0;
std::int64_t g_callPeak = 0;
std::uint64_t g_allocations = 0;

void Track(void* pointer, bool allocated) {
  if (!t_metering || pointer == nullptr) return;
  const auto bytes = static_cast<std::int64_t>(malloc_usable_size(pointer));
  g_live += allocated ? bytes : -bytes;
  if (allocated) ++g_allocations;
  g_callPeak = std::max(g_callPeak, g_live - g_callStart);
}

}  // namespace

void* operator new(std::size_t size) {
  void* pointer = std::malloc(size == 0 ? 1 : size);
  if (pointer == nullptr) throw std::bad_alloc();
  Track(pointer, true);
  return pointer;
}
void operator delete(void* pointer) noexcept {
  Track(pointer, false);
  std::free(pointer);
}
void operator delete(void* pointer, std::size_t) noexcept {
  Track(pointer, false);
  std::free(pointer);
}

namespace {

// Counts user-space instructions with perf_event_open when allowed, and toggles callgrind's
// collection when running under it (the two never both apply: valgrind has no PMU).
class InstructionMeter final : public bristle::WorkMeter {
 public:
  InstructionMeter() {
    perf_event_attr attr{};
    attr.type = PERF_TYPE_HARDWARE;
    attr.size = sizeof(attr);
    attr.config = PERF_COUNT_HW_INSTRUCTIONS;
    attr.disabled = 1;
    attr.exclude_kernel = 1;
    attr.exclude_hv = 1;
    if (RUNNING_ON_VALGRIND == 0) m_fd = static_cast<int>(syscall(SYS_perf_event_open, &attr, 0, -1, -1, 0));
  }
  ~InstructionMeter() override {
    if (m_fd >= 0) close(m_fd);
  }
  InstructionMeter(const InstructionMeter&) = delete;
  InstructionMeter& operator=(const InstructionMeter&) = delete;

  void Resume() override {
    t_metering = true;
    if (m_fd >= 0) ioctl(m_fd, PERF_EVENT_IOC_ENABLE, 0);
    CALLGRIND_TOGGLE_COLLECT;
  }
  void Pause() override {
    CALLGRIND_TOGGLE_COLLECT;
    if (m_fd >= 0) ioctl(m_fd, PERF_EVENT_IOC_DISABLE, 0);
    t_metering = false;
    m_scratchPeak = std::max(m_scratchPeak, g_callPeak);
  }
  void BeginCall() override {
    // Heap allocated since the call began, across its sensor calls: the call's scratch.
    g_callStart = g_live;
    g_callPeak = 0;
  }

  bool PerfAvailable() const { return m_fd >= 0; }
  std::uint64_t Instructions() const {
    std::uint64_t count = 0;
    if (m_fd >= 0 && read(m_fd, &count, sizeof(count)) != static_cast<ssize_t>(sizeof(count))) return 0;
    return count;
  }
  std::int64_t ScratchPeak() const { return m_scratchPeak; }

 private:
  int m_fd = -1;
  std::int64_t m_scratchPeak = 0;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fputs("usage: bench_budget_compute SCENARIO [key.path=value ...]\n", stderr);
    return 2;
  }
  try {
    std::vector<bristle::Override> overrides;
    for (int i = 2; i < argc; ++i) overrides.push_back(bristle::ParseSetOption(argv[i]));
    const auto file = bristle::FindScenarioFile(argv[1]);
    if (!file) {
      std::fprintf(stderr, "bench_budget_compute: scenario '%s' not found\n", argv[1]);
      return 2;
    }
    const bristle::Scenario scenario = bristle::LoadScenarioFile(*file, overrides);
    InstructionMeter meter;
    const bristle::BudgetReport report = bristle::MeasureBudget(scenario, &meter);
    const std::uint64_t robot_rounds = report.probe.decide_calls;
    nlohmann::json line;
    line["scenario"] = report.scenario;
    line["behavior"] = report.behavior;
    line["robots"] = report.robots;
    line["noise"] = report.sigma;
    line["rounds"] = report.rounds;
    line["success"] = report.success;
    line["robot_rounds"] = robot_rounds;
    line["communicate_calls"] = report.probe.communicate_calls;
    line["counter"] = meter.PerfAvailable() ? "perf_event_open" : (RUNNING_ON_VALGRIND != 0 ? "callgrind" : "none");
    line["perf_instructions"] = meter.PerfAvailable() ? nlohmann::json(meter.Instructions()) : nlohmann::json();
    line["perf_instructions_per_robot_round"] =
        meter.PerfAvailable() && robot_rounds > 0
            ? nlohmann::json(static_cast<double>(meter.Instructions()) / static_cast<double>(robot_rounds))
            : nlohmann::json();
    line["scratch_peak_bytes"] = meter.ScratchPeak();
    line["allocations_per_robot_round"] =
        robot_rounds > 0 ? static_cast<double>(g_allocations) / static_cast<double>(robot_rounds) : 0.0;
    line["state_bytes_max"] = report.probe.state_bytes_max ? nlohmann::json(*report.probe.state_bytes_max) : nlohmann::json();
    std::cout << line.dump() << "\n";
  } catch (const bristle::ScenarioError& error) {
    std::fprintf(stderr, "bench_budget_compute: %s\n", error.what());
    return 2;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "bench_budget_compute: error: %s\n", error.what());
    return 1;
  }
  return 0;
}
