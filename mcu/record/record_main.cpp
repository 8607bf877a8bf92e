// SPDX-License-Identifier: MIT
// bristle_mcu_record SCENARIO OUT.bin [--rounds R] [--set key=value]...: runs the scenario on the
// host (its evaluator may stop it early, as `bristle run` does) with every controller behind a
// recorder, and writes each robot's senses and outputs for the mcu replay (mcu/recording.md).
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "bristle/api/forwarding_perception.h"
#include "bristle/engine/observer.h"
#include "bristle/metrics/evaluators.h"
#include "bristle/registry/registry.h"
#include "bristle/scenarios/scenario.h"
#include "bristle/scenarios/setup.h"

namespace {
using namespace bristle;

class Bytes {
 public:
  template <class T>
  void Put(const T& value) {
    const auto* bytes = reinterpret_cast<const std::uint8_t*>(&value);
    m_data.insert(m_data.end(), bytes, bytes + sizeof(T));
  }
  void Text8(const std::string& text) {
    if (text.size() > 255) throw std::runtime_error("name longer than 255 bytes: " + text);
    Put(static_cast<std::uint8_t>(text.size()));
    m_data.insert(m_data.end(), text.begin(), text.end());
  }
  void Raw(const std::uint8_t* bytes, std::size_t size) { m_data.insert(m_data.end(), bytes, bytes + size); }
  void Append(const Bytes& other) { m_data.insert(m_data.end(), other.m_data.begin(), other.m_data.end()); }
  std::size_t Size() const { return m_data.size(); }
  const std::vector<std::uint8_t>& Data() const { return m_data; }
  void Clear() { m_data.clear(); }

 private:
  std::vector<std::uint8_t> m_data;
};

// Remembers every beacon the controller asks for this round (names and answers).
class BeaconLog final : public ForwardingPerception {
 public:
  BeaconLog(const Perception& inner, std::vector<std::pair<std::string, std::optional<double>>>& beacons)
      : ForwardingPerception(inner), m_beacons(beacons) {}
  std::optional<double> BeaconDistance(std::string_view name) const override {
    const std::optional<double> value = Inner().BeaconDistance(name);
    for (const auto& [known, answer] : m_beacons) {
      if (known == name) return value;
    }
    m_beacons.emplace_back(std::string(name), value);
    return value;
  }

 private:
  std::vector<std::pair<std::string, std::optional<double>>>& m_beacons;
};

struct RobotLog {
  Uid uid = 0;
  Bytes blocks;
  std::uint32_t rounds = 0;
};

// One robot's controller behind the recorder: each round's readings (every readable robot),
// the beacons asked, Decide's inbox, and both outputs go into one block of its log.
class RecordingController final : public Controller {
 public:
  RecordingController(std::unique_ptr<Controller> inner, RobotLog& log) : m_inner(std::move(inner)), m_log(log) {}

  std::optional<Message> Communicate(const Perception& perception) override {
    m_beacons.clear();
    m_round = perception.Round();
    m_readable.clear();
    for (std::size_t i = 0; i < perception.NeighborCount(); ++i) {
      const Uid other = perception.NeighborAt(i);
      m_readable.emplace_back(other, perception.Distance(other));
    }
    const BeaconLog logged(perception, m_beacons);
    m_message = m_inner->Communicate(logged);
    return m_message;
  }

  Decision Decide(const Perception& perception) override {
    const BeaconLog logged(perception, m_beacons);
    const Decision decision = m_inner->Decide(logged);
    Bytes block;
    block.Put(static_cast<std::int64_t>(m_round));
    block.Put(static_cast<std::uint32_t>(m_readable.size()));
    for (const auto& [uid, value] : m_readable) {
      block.Put(static_cast<std::uint32_t>(uid));
      block.Put(static_cast<std::uint8_t>(value ? 1 : 0));
      block.Put(value.value_or(0.0));
    }
    block.Put(static_cast<std::uint32_t>(m_beacons.size()));
    for (const auto& [name, value] : m_beacons) {
      block.Text8(name);
      block.Put(static_cast<std::uint8_t>(value ? 1 : 0));
      block.Put(value.value_or(0.0));
    }
    const InboxView inbox = perception.Inbox();
    block.Put(static_cast<std::uint32_t>(inbox.size()));
    for (std::size_t i = 0; i < inbox.size(); ++i) {
      block.Put(static_cast<std::uint32_t>(inbox[i].sender));
      block.Put(inbox[i].size);
      block.Raw(inbox[i].payload.data(), inbox[i].size);
    }
    block.Put(static_cast<std::uint8_t>(m_message ? 1 : 0));
    block.Put(static_cast<std::uint8_t>(m_message ? m_message->size : 0));
    if (m_message) block.Raw(m_message->payload.data(), m_message->size);
    block.Put(decision.command.speed);
    block.Put(decision.command.turn);
    block.Put(static_cast<std::uint8_t>(decision.status));
    m_log.blocks.Put(static_cast<std::uint32_t>(block.Size()));
    m_log.blocks.Append(block);
    ++m_log.rounds;
    return decision;
  }

  Status InitialStatus() const override { return m_inner->InitialStatus(); }
  std::vector<std::pair<std::string, std::int64_t>> Counters() const override { return m_inner->Counters(); }
  std::optional<std::size_t> StateBytes() const override { return m_inner->StateBytes(); }

 private:
  std::unique_ptr<Controller> m_inner;
  RobotLog& m_log;
  std::int64_t m_round = 0;
  std::vector<std::pair<Uid, std::optional<double>>> m_readable;
  std::vector<std::pair<std::string, std::optional<double>>> m_beacons;
  std::optional<Message> m_message;
};

void PutParams(Bytes& out, const Params& params) {
  out.Put(static_cast<std::uint32_t>(params.Values().size()));
  for (const auto& [name, value] : params.Values()) {
    out.Text8(name);
    out.Put(static_cast<std::uint8_t>(value.index()));
    if (const auto* flag = std::get_if<bool>(&value)) out.Put(static_cast<std::uint8_t>(*flag ? 1 : 0));
    if (const auto* integer = std::get_if<std::int64_t>(&value)) out.Put(*integer);
    if (const auto* real = std::get_if<double>(&value)) out.Put(*real);
    if (const auto* text = std::get_if<std::string>(&value)) {
      out.Put(static_cast<std::uint16_t>(text->size()));
      out.Raw(reinterpret_cast<const std::uint8_t*>(text->data()), text->size());
    }
    if (const auto* table = std::get_if<ParamTable>(&value)) {
      out.Put(static_cast<std::uint32_t>(table->size()));
      for (const auto& row : *table) {
        out.Put(static_cast<std::uint32_t>(row.size()));
        for (const double cell : row) out.Put(cell);
      }
    }
  }
}

int Usage() {
  std::fputs("usage: bristle_mcu_record SCENARIO OUT.bin [--rounds R] [--set key=value]...\n", stderr);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) return Usage();
  try {
    std::vector<Override> overrides;
    std::int64_t rounds_cap = -1;
    for (int i = 3; i < argc; ++i) {
      const std::string option = argv[i];
      if (i + 1 >= argc) return Usage();
      if (option == "--set") {
        overrides.push_back(ParseSetOption(argv[++i]));
      } else if (option == "--rounds") {
        rounds_cap = std::stoll(argv[++i]);
        if (rounds_cap < 1) {
          std::fputs("bristle_mcu_record: --rounds must be >= 1\n", stderr);
          return 2;
        }
      } else {
        return Usage();
      }
    }
    const auto file = FindScenarioFile(argv[1]);
    if (!file) {
      std::fprintf(stderr, "bristle_mcu_record: scenario '%s' not found\n", argv[1]);
      return 2;
    }
    const Scenario scenario = LoadScenarioFile(*file, overrides);
    std::vector<RobotLog> logs(static_cast<std::size_t>(scenario.robots));
    ControllerFactory inner = MakeControllerFactory(scenario);
    const ControllerFactory recording = [&](const ControllerContext& context) -> std::unique_ptr<Controller> {
      RobotLog& log = logs[context.uid - 1];
      log.uid = context.uid;
      return std::make_unique<RecordingController>(inner(context), log);
    };
    WorldDef def = scenario.world;
    def.threads = 1;
    World world(def, InitialPoses(scenario), recording);
    std::unique_ptr<Evaluator> evaluator = MakeEvaluator(scenario.behavior, scenario.params, scenario.world);
    std::vector<Observer*> observers{evaluator.get()};
    const std::int64_t limit = rounds_cap > 0 ? std::min(rounds_cap, scenario.rounds) : scenario.rounds;
    const std::int64_t ran = RunRounds(world, limit, observers);

    Bytes header;
    header.Raw(reinterpret_cast<const std::uint8_t*>("BRMC"), 4);
    header.Put(std::uint32_t{1});
    header.Text8(scenario.behavior);
    header.Put(static_cast<std::uint32_t>(scenario.robots));
    header.Put(def.robot.diameter);
    header.Put(def.robot.max_step);
    header.Put(def.robot.max_turn);
    header.Put(static_cast<std::uint32_t>(def.radio.max_bytes));
    PutParams(header, scenario.params);
    header.Put(static_cast<std::uint32_t>(logs.size()));
    header.Put(static_cast<std::uint32_t>(ran));
    const std::string out = argv[2];
    const std::string tmp = out + ".tmp";
    {
      std::ofstream stream(tmp, std::ios::binary | std::ios::trunc);
      stream.write(reinterpret_cast<const char*>(header.Data().data()), static_cast<std::streamsize>(header.Size()));
      for (const RobotLog& log : logs) {
        if (log.rounds != static_cast<std::uint32_t>(ran)) throw std::runtime_error("a robot missed a round");
        stream.write(reinterpret_cast<const char*>(&log.uid), sizeof(std::uint32_t));
        stream.write(reinterpret_cast<const char*>(log.blocks.Data().data()),
                     static_cast<std::streamsize>(log.blocks.Size()));
      }
      if (!stream) throw std::runtime_error("cannot write " + tmp);
    }
    if (std::rename(tmp.c_str(), out.c_str()) != 0) throw std::runtime_error("cannot rename " + tmp + " to " + out);
    std::printf("{\"scenario\": \"%s\", \"behavior\": \"%s\", \"robots\": %d, \"rounds\": %lld}\n",
                scenario.name.c_str(), scenario.behavior.c_str(), scenario.robots, static_cast<long long>(ran));
    return 0;
  } catch (const ScenarioError& error) {
    std::fprintf(stderr, "bristle_mcu_record: %s\n", error.what());
    return 2;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "bristle_mcu_record: %s\n", error.what());
    return 1;
  }
}
