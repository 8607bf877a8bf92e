// SPDX-License-Identifier: MIT
// Placement, determinism, definitions and the plain-text outputs.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>

#include "bristle/engine/observer.h"
#include "bristle/engine/trace.h"
#include "bristle/engine/world.h"
#include "test_support.h"

namespace bristle {
namespace {
using test::kDeg;

TEST(Placement, RandomPosesAreInsideAndApart) {
  const WorldDef def;
  const auto poses = RandomPlacement(def, 400, 5);
  ASSERT_EQ(poses.size(), 400U);
  for (std::size_t i = 0; i < poses.size(); ++i) {
    EXPECT_GE(poses[i].x, 0.125);
    EXPECT_LE(poses[i].x, 9.875);
    EXPECT_GE(poses[i].y, 0.125);
    EXPECT_LE(poses[i].y, 9.875);
    EXPECT_GT(poses[i].heading, -std::numbers::pi - 1e-12);
    EXPECT_LE(poses[i].heading, std::numbers::pi);
    for (std::size_t j = 0; j < i; ++j) {
      ASSERT_GE(std::hypot(poses[i].x - poses[j].x, poses[i].y - poses[j].y), 0.25) << i << " and " << j;
    }
  }
}

TEST(Placement, SeededAndRepeatable) {
  const WorldDef def;
  const auto a = RandomPlacement(def, 15, 1);
  const auto b = RandomPlacement(def, 15, 1);
  const auto c = RandomPlacement(def, 15, 2);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].x, b[i].x);
    EXPECT_EQ(a[i].heading, b[i].heading);
  }
  EXPECT_NE(a[0].x, c[0].x);
}

TEST(Placement, TooManyRobotsIsAClearError) {
  const WorldDef def;
  try {
    RandomPlacement(def, 2000, 1);
    FAIL() << "2000 robots cannot be placed in a 10 x 10 room";
  } catch (const DefinitionError& error) {
    EXPECT_EQ(error.Key(), "robots");
    EXPECT_NE(std::string(error.what()).find("do not fit"), std::string::npos);
  }
  EXPECT_THROW(RandomPlacement(def, 0, 1), DefinitionError);
}

TEST(World, ListedPosesOutsideOrOverlappingAreRejected) {
  const WorldDef def;
  const std::vector<Pose> outside{{0.1, 5.0, 0.0}};
  EXPECT_THROW(World(def, outside, test::Everyone({})), DefinitionError);
  const std::vector<Pose> overlapping{{5.0, 5.0, 0.0}, {5.2, 5.0, 0.0}};
  try {
    World world(def, overlapping, test::Everyone({}));
    FAIL();
  } catch (const DefinitionError& error) {
    EXPECT_EQ(error.Key(), "placement.robots[1]");
  }
  const std::vector<Pose> nan_pose{{std::nan(""), 5.0, 0.0}};
  EXPECT_THROW(World(def, nan_pose, test::Everyone({})), DefinitionError);
  EXPECT_THROW(World(def, std::vector<Pose>{}, test::Everyone({})), DefinitionError);
}

struct BadDef {
  const char* key;
  void (*spoil)(WorldDef&);
};

class Definitions : public ::testing::TestWithParam<BadDef> {};

TEST_P(Definitions, BadValuesNameTheirKey) {
  WorldDef def;
  GetParam().spoil(def);
  try {
    Validate(def);
    FAIL() << "expected a DefinitionError for " << GetParam().key;
  } catch (const DefinitionError& error) {
    EXPECT_EQ(error.Key(), GetParam().key);
    EXPECT_NE(std::string(error.what()).find(GetParam().key), std::string::npos);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Keys, Definitions,
    ::testing::Values(BadDef{"room.size", [](WorldDef& d) { d.room_size = -1.0; }},
                      BadDef{"room.size", [](WorldDef& d) { d.room_size = std::nan(""); }},
                      BadDef{"robot.diameter", [](WorldDef& d) { d.robot.diameter = 0.0; }},
                      BadDef{"robot.diameter", [](WorldDef& d) { d.robot.diameter = -0.25; }},
                      BadDef{"robot.max_step", [](WorldDef& d) { d.robot.max_step = -0.1; }},
                      BadDef{"robot.max_turn_deg", [](WorldDef& d) { d.robot.max_turn = 4.0; }},
                      BadDef{"sensing.sigma", [](WorldDef& d) { d.sensing.sigma = -0.01; }},
                      BadDef{"sensing.sigma", [](WorldDef& d) { d.sensing.sigma = std::numeric_limits<double>::infinity(); }},
                      BadDef{"sensing.range", [](WorldDef& d) { d.sensing.range = -1.0; }},
                      BadDef{"radio.range", [](WorldDef& d) { d.radio.range = std::nan(""); }},
                      BadDef{"radio.max_bytes", [](WorldDef& d) { d.radio.max_bytes = 65; }},
                      BadDef{"physics.substeps", [](WorldDef& d) { d.physics.substeps = 0; }},
                      BadDef{"physics.drive_force", [](WorldDef& d) { d.physics.drive_force = 0.0; }},
                      BadDef{"beacons[0].x", [](WorldDef& d) { d.beacons.push_back({"P", 12.0, 5.0, 0.0, 0.0}); }}));

// Hashes the full body state after every round.
std::vector<std::uint64_t> HashRun(std::uint64_t seed) {
  WorldDef def;
  def.seed = seed;
  def.sensing.sigma = 0.1;
  const auto poses = RandomPlacement(def, 40, seed);
  // Noise-driven steering with many contacts: any nondeterminism shows up quickly.
  World world(def, poses, [](const ControllerContext&) -> std::unique_ptr<Controller> {
    return std::make_unique<test::LambdaController>([](const Perception& p) {
      const double d = *p.Distance(p.Self() == 1 ? 2 : 1);
      return Command{0.1, std::fmod(d * 100.0, 20.0) * kDeg - 10.0 * kDeg};
    });
  });
  std::vector<std::uint64_t> hashes;
  for (int round = 0; round < 300; ++round) {
    world.Step();
    hashes.push_back(world.StateHash());
  }
  EXPECT_GT(world.Contacts().RobotRobot(), 0) << "the determinism scene should have contacts";
  return hashes;
}

TEST(Determinism, SameSeedSameHashEveryRound) {
  const auto first = HashRun(3);
  const auto second = HashRun(3);
  ASSERT_EQ(first.size(), second.size());
  for (std::size_t round = 0; round < first.size(); ++round) ASSERT_EQ(first[round], second[round]) << "round " << round + 1;
}

TEST(Determinism, DifferentSeedDifferentHash) { EXPECT_NE(HashRun(3).back(), HashRun(4).back()); }

// Stops the run after a fixed round.
class StopAt final : public Observer {
 public:
  explicit StopAt(std::int64_t round) : m_round(round) {}
  void OnStart(const World& world) override { started = world.Round() == 0; }
  void OnRound(const World& world) override { m_last = world.Round(); }
  void OnFinish(const World&) override { finished = true; }
  bool WantsStop() const override { return m_last >= m_round; }
  bool started = false;
  bool finished = false;

 private:
  std::int64_t m_round;
  std::int64_t m_last = 0;
};

TEST(RunRounds, StopsAtTheLimitOrWhenAnObserverAsks) {
  const std::vector<Pose> poses{{5.0, 5.0, 0.0}};
  World world(WorldDef{}, poses, test::Everyone({0.1, 0.0}));
  StopAt stop(7);
  Observer* observers[] = {&stop};
  EXPECT_EQ(RunRounds(world, 100, observers), 7);
  EXPECT_TRUE(stop.started);
  EXPECT_TRUE(stop.finished);
  World other(WorldDef{}, poses, test::Everyone({0.1, 0.0}));
  StopAt never(1000);
  Observer* more[] = {&never};
  EXPECT_EQ(RunRounds(other, 12, more), 12);
  EXPECT_EQ(other.Round(), 12);
}

TEST(Outputs, TraceHasRoundZeroAndEveryRound) {
  const std::vector<Pose> poses{{5.0, 5.0, 0.0}, {2.0, 2.0, 1.0}};
  World world(WorldDef{}, poses, test::Everyone({0.1, 0.0}));
  std::ostringstream out;
  TraceWriter trace(out);
  Observer* observers[] = {&trace};
  RunRounds(world, 3, observers);
  std::istringstream lines(out.str());
  std::string line;
  std::vector<std::string> rows;
  while (std::getline(lines, line)) rows.push_back(line);
  ASSERT_EQ(rows.size(), 1U + 4U * 2U);
  EXPECT_EQ(rows[0], "round,uid,x,y,heading,status");
  EXPECT_EQ(rows[1], "0,1,5,5,0,searching");
  EXPECT_EQ(rows[2].rfind("0,2,2,2,1,", 0), 0U);
  EXPECT_EQ(rows[3].rfind("1,1,5.1", 0), 0U) << rows[3];
  EXPECT_NE(rows[3].find(",scripted"), std::string::npos);
}

// Reports a chosen status before its first decision.
class Announces final : public Controller {
 public:
  Decision Decide(const Perception&) override { return {{}, Status::Stopped}; }
  Status InitialStatus() const override { return Status::Leader; }
};

TEST(Outputs, RoundZeroShowsEachControllersInitialStatus) {
  const std::vector<Pose> poses{{5.0, 5.0, 0.0}};
  World world(WorldDef{}, poses, [](const ControllerContext&) -> std::unique_ptr<Controller> {
    return std::make_unique<Announces>();
  });
  EXPECT_EQ(world.Robots()[0].status, Status::Leader);
  world.Step();
  EXPECT_EQ(world.Robots()[0].status, Status::Stopped);
}

TEST(Outputs, ContactsCsvNamesWallsAndLeavesOpenEndsEmpty) {
  const std::vector<Pose> poses{{0.3, 5.0, std::numbers::pi}, {4.0, 5.0, 0.0}, {4.5, 5.0, std::numbers::pi}};
  World world(WorldDef{}, poses, test::Everyone({0.1, 0.0}));
  for (int round = 0; round < 5; ++round) world.Step();
  std::ostringstream out;
  WriteContactsCsv(world.Contacts(), out);
  const std::string csv = out.str();
  EXPECT_EQ(csv.rfind("begin_round,end_round,a,b,kind,peak_impulse,x,y,approach_speed\n", 0), 0U);
  EXPECT_NE(csv.find(",,1,left,wall,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",,2,3,robot,"), std::string::npos) << csv;
}

}  // namespace
}  // namespace bristle
