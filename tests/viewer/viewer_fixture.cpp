// SPDX-License-Identifier: MIT
// A small known run for the browser test: five robots on fixed arcs (two of them driven into
// each other, one into a wall), statuses that change mid-run, readings and messages recorded.
// Writes DIR/viewer.html and DIR/expected.json (every round as the page decodes it, for pixels).
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <numbers>
#include <string>

#include "bristle/engine/observer.h"
#include "bristle/engine/world.h"
#include "bristle/viewer/viewer.h"

namespace bristle {
namespace {

constexpr std::int64_t kRounds = 80;

// Drives a fixed arc, shows a status that changes at round 40, reads everyone and broadcasts its UID.
class FixtureController final : public Controller {
 public:
  FixtureController(Uid uid, double speed, double turn) : m_uid(uid), m_speed(speed), m_turn(turn) {}
  std::optional<Message> Communicate(const Perception& perception) override {
    Message message;
    message.Append(static_cast<std::uint16_t>(m_uid));
    message.Append(static_cast<std::uint8_t>(perception.Round() & 0xFF));
    return message;
  }
  Decision Decide(const Perception& perception) override {
    for (std::size_t i = 0; i < perception.NeighborCount(); ++i) (void)perception.Distance(perception.NeighborAt(i));
    (void)perception.BeaconDistance("P");
    static constexpr Status kBefore[] = {Status::Leader, Status::Searching, Status::Close, Status::Aware,
                                         Status::Stopped};
    static constexpr Status kAfter[] = {Status::Leader, Status::OnCircle, Status::Unaware, Status::Aware,
                                        Status::Scripted};
    // Index each table on its own: GCC 12 under -fsanitize (the asan preset) took the selected array
    // for an uninitialised temporary (-Wmaybe-uninitialized).
    const std::size_t slot = (m_uid - 1) % 5;
    const Status status = perception.Round() < 40 ? kBefore[slot] : kAfter[slot];
    return {{m_speed, m_turn}, status};
  }

 private:
  Uid m_uid;
  double m_speed;
  double m_turn;
};

struct Lane {
  Pose pose;
  double speed;
  double turn;
};

int Run(const std::string& folder) {
  WorldDef def;
  def.sensing.sigma = 0.01;
  def.beacons.push_back({"P", 5.0, 5.0, 2.0, 0.3});
  const double deg = std::numbers::pi / 180.0;
  const Lane lanes[] = {
      {{2.0, 2.0, 0.0}, 0.05, 2.0 * deg},                          // 1: leader, slow left arc
      {{4.0, 7.0, 0.0}, 0.08, 0.0},                                // 2: head-on with robot 3
      {{8.0, 7.0, std::numbers::pi}, 0.08, 0.0},                   // 3
      {{7.0, 2.0, -std::numbers::pi / 2}, 0.06, 0.0},              // 4: into the bottom wall
      {{2.0, 8.5, std::numbers::pi / 2 + 0.3}, 0.04, -3.0 * deg},  // 5: right arc
  };
  std::vector<Pose> poses;
  for (const Lane& lane : lanes) poses.push_back(lane.pose);
  World world(def, poses, [&](const ControllerContext& context) -> std::unique_ptr<Controller> {
    const Lane& lane = lanes[context.uid - 1];
    return std::make_unique<FixtureController>(context.uid, lane.speed, lane.turn);
  });

  ViewerOptions options;
  options.readings = true;
  options.messages = true;
  options.title = "viewer fixture";
  ViewerRecorder recorder(options);
  recorder.Prepare(world);

  // The expected state is taken from the trace's own quantization, exactly what the page decodes.
  std::ofstream expected(folder + "/expected.json");
  expected << "{\"room\":" << def.room_size << ",\"diameter\":" << def.robot.diameter << ",\"rounds\":" << kRounds
           << ",\"frames\":[";
  struct Snapshot : Observer {
    ViewerRecorder* recorder = nullptr;
    std::ofstream* out = nullptr;
    void OnStart(const World& w) override { Write(w); }
    void OnRound(const World& w) override { Write(w); }
    void Write(const World& w) {
      const ViewerTrace& trace = recorder->Trace();
      const ViewerColors colors;
      *out << (w.Round() == 0 ? "" : ",") << "{\"round\":" << w.Round() << ",\"robots\":[";
      for (const RobotState& r : w.Robots()) {
        const Rgb c = colors.status[static_cast<std::size_t>(r.status)];
        char line[256];
        std::snprintf(line, sizeof line,
                      "%s{\"uid\":%u,\"x\":%.9g,\"y\":%.9g,\"heading\":%.9g,\"status\":\"%s\",\"rgb\":[%d,%d,%d]}",
                      r.uid == 1 ? "" : ",", r.uid, trace.DecodedPosition(r.x), trace.DecodedPosition(r.y), r.heading,
                      std::string(StatusName(r.status)).c_str(), c.r, c.g, c.b);
        *out << line;
      }
      *out << "]}";
    }
  } snapshot;
  snapshot.recorder = &recorder;
  snapshot.out = &expected;

  Observer* observers[] = {&recorder, &snapshot};
  RunRounds(world, kRounds, observers);

  expected << "],\"contacts\":[";
  bool first = true;
  for (const ContactEvent& event : world.Contacts().Events()) {
    expected << (first ? "" : ",") << "{\"begin_round\":" << event.begin_round << ",\"end_round\":" << event.end_round
             << ",\"a\":" << event.a << ",\"b\":" << event.b << ",\"x\":" << event.x << ",\"y\":" << event.y
             << ",\"wall\":\"" << (event.kind == ContactKind::Wall ? WallName(event.wall) : "") << "\"}";
    first = false;
  }
  expected << "]}\n";
  expected.close();
  if (!expected) {
    std::cerr << "viewer_fixture: cannot write " << folder << "/expected.json\n";
    return 1;
  }
  recorder.WriteViewer(folder + "/viewer.html");
  const ViewerTrace& trace = recorder.Trace();
  std::cout << "viewer_fixture: " << trace.Frames() << " rounds x " << trace.Robots() << " robots, "
            << world.Contacts().Events().size() << " contacts\n";
  return 0;
}

}  // namespace
}  // namespace bristle

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: viewer_fixture DIR (writes DIR/viewer.html and DIR/expected.json)\n";
    return 2;
  }
  try {
    return bristle::Run(argv[1]);
  } catch (const std::exception& error) {
    std::cerr << "viewer_fixture: " << error.what() << '\n';
    return 1;
  }
}
