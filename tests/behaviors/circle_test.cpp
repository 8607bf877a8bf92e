// SPDX-License-Identifier: MIT
// circle: the band rules (5)-(7) with both memory rules, and part 2's ripple, by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <random>

#include "bristle/api/static_perception.h"
#include "bristle/behaviors/circle.h"
#include "bristle/behaviors/registry.h"
#include "bristle/behaviors/wire.h"

namespace bristle {
namespace {

CircleConfig Config(const std::string& variant, int n = 15) {
  ControllerContext context;
  context.robot_count = n;
  const BehaviorInfo* info = FindBehavior("circle");
  return MakeCircleConfig(context, ResolveParams(info->params, {{"variant", variant}}));
}

TEST(Circle, BandRulesFiveSixSeven) {
  const CircleConfig config = Config("literal");  // r = 3, Delta = 0.5, no debouncing
  CircleController robot(1, 15, config);
  EXPECT_LT(robot.BandCommand(2.0).turn, 0.0);  // (5) inside: slightly right
  EXPECT_NEAR(robot.BandCommand(2.0).turn, -config.inner_turn, 1e-12);
  // Entering the band from (5): hard left, once; then the circle's own turn radius.
  EXPECT_NEAR(robot.BandCommand(3.0).turn, config.max_turn, 1e-12);
  EXPECT_NEAR(robot.BandCommand(3.0).turn, config.speed / 3.0, 1e-12);
  // (7) outside: left with a radius below r.
  const double outer = robot.BandCommand(3.5).turn;
  EXPECT_GT(outer, config.speed / 3.0);
  EXPECT_EQ(robot.Crossings(), 1);
  // Entering the band from (7): hard right.
  EXPECT_NEAR(robot.BandCommand(3.1).turn, -config.max_turn, 1e-12);
}

TEST(Circle, OuterTurnRadiusGrowsWithCrossings) {
  CircleController robot(1, 15, Config("literal"));
  robot.BandCommand(3.0);
  std::vector<double> turns;
  for (int k = 0; k < 4; ++k) {
    turns.push_back(robot.BandCommand(3.6).turn);  // cross (6) -> (7)
    robot.BandCommand(3.0);                        // back into the band
  }
  EXPECT_EQ(robot.Crossings(), 4);
  for (std::size_t i = 1; i < turns.size(); ++i) EXPECT_LT(turns[i], turns[i - 1]);  // gentler each time
  EXPECT_GT(turns.back(), 0.1 / 3.0);  // but always tighter than the circle itself
}

TEST(Circle, RobustDebouncesEdgesAndWidensTheBand) {
  const CircleConfig config = Config("robust");
  EXPECT_DOUBLE_EQ(config.band, 1.0);
  CircleController robot(1, 15, config);
  // A while in the band with exact readings: the robot's noise estimate is 0, so no edge margin.
  for (int i = 0; i < 40; ++i) robot.BandCommand(3.0);
  // One noisy reading outside the band is not a crossing.
  EXPECT_NEAR(robot.BandCommand(3.6).turn, config.speed / 3.0, 1e-12);
  EXPECT_NEAR(robot.BandCommand(3.0).turn, config.speed / 3.0, 1e-12);
  EXPECT_EQ(robot.Crossings(), 0);
  robot.BandCommand(3.6);
  robot.BandCommand(3.6);  // two rounds running: now it counts
  EXPECT_EQ(robot.Crossings(), 1);
  EXPECT_EQ(robot.Zone(), BandZone::Outer);
}

// Out of the band for `outside` rounds at `reading`, then back at r: returns the turns made
// outside (summed) and the entry turn.
std::pair<double, double> Excursion(CircleController& robot, double reading, int outside) {
  for (int i = 0; i < 40; ++i) robot.BandCommand(3.0);  // exact readings: no edge margin
  robot.BandCommand(reading);                           // the first reading outside is not yet in force
  double turned = 0.0;
  for (int i = 0; i < outside - 1; ++i) turned += robot.BandCommand(reading).turn;
  turned += robot.BandCommand(3.0).turn;  // one reading back in: still outside (debounced)
  EXPECT_NE(robot.Zone(), BandZone::Band);
  const double entry = robot.BandCommand(3.0).turn;
  EXPECT_EQ(robot.Zone(), BandZone::Band);
  return {turned, entry};
}

TEST(Circle, RobustEntryAfterAGrazeUndoesOnlyTheTurningOutside) {
  const CircleConfig config = Config("robust");
  ASSERT_EQ(config.graze_rounds, 2);
  {
    // Two rounds past the outer edge: (7) turned left a little, and the entry turn takes back just that.
    CircleController robot(1, 15, config);
    const auto [turned, entry] = Excursion(robot, 3.6, 2);
    EXPECT_GT(turned, 0.0);
    EXPECT_LT(turned, config.max_turn);
    EXPECT_NEAR(entry, -turned, 1e-12);
  }
  {
    // The same past the inner edge: (5) turned right, the entry turns left by as much.
    CircleController robot(1, 15, config);
    const auto [turned, entry] = Excursion(robot, 2.4, 2);
    EXPECT_NEAR(turned, -2.0 * config.inner_turn, 1e-12);
    EXPECT_NEAR(entry, 2.0 * config.inner_turn, 1e-12);
  }
  {
    // A longer excursion is no graze: memory rule 1's hard turn.
    CircleController robot(1, 15, config);
    EXPECT_NEAR(Excursion(robot, 3.6, 3).second, -config.max_turn, 1e-12);
  }
  {
    // graze_rounds = 0 (and the literal variant): the hard turn after any excursion.
    ControllerContext context;
    context.robot_count = 15;
    const CircleConfig off =
        MakeCircleConfig(context, ResolveParams(FindBehavior("circle")->params, {{"graze_rounds", std::int64_t{0}}}));
    CircleController robot(1, 15, off);
    EXPECT_NEAR(Excursion(robot, 3.6, 2).second, -off.max_turn, 1e-12);
    EXPECT_EQ(Config("literal").graze_rounds, 0);
  }
}

TEST(Circle, RobustGoesStraightWhileClosingInFromFarOutside) {
  CircleController robot(1, 15, Config("robust"));
  EXPECT_GT(robot.BandCommand(6.0).turn, 0.0);          // no derivative yet: turn left
  EXPECT_DOUBLE_EQ(robot.BandCommand(5.92).turn, 0.0);  // closing in at 0.08 a round: straight
  CircleController literal(1, 15, Config("literal"));
  literal.BandCommand(6.0);
  EXPECT_GT(literal.BandCommand(5.92).turn, 0.0);  // literal keeps looping left
}

// Gaussian readings the same on every platform: mt19937 is fully specified, std::normal_distribution
// is not, so Box-Muller by hand.
class Gaussian {
 public:
  explicit Gaussian(std::uint32_t seed) : m_engine(seed) {}
  double operator()() {
    const double u1 = (static_cast<double>(m_engine()) + 1.0) / 4294967297.0;
    const double u2 = static_cast<double>(m_engine()) / 4294967296.0;
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }

 private:
  std::mt19937 m_engine;
};

CircleConfig RobustWith(const std::string& name, ParamValue value) {
  ControllerContext context;
  context.robot_count = 15;
  return MakeCircleConfig(context, ResolveParams(FindBehavior("circle")->params, {{name, std::move(value)}}));
}

TEST(Circle, RobustEstimatesItsOwnReadingNoise) {
  // Noisy readings of a fixed distance: the estimate finds sigma from the second differences.
  for (const double sigma : {0.01, 0.05}) {
    CircleController robot(1, 15, Config("robust"));
    Gaussian noise(7);
    for (int i = 0; i < 2000; ++i) robot.BandCommand(3.0 + sigma * noise());
    EXPECT_NEAR(robot.NoiseEstimate(), sigma, 0.25 * sigma) << sigma;
  }
  // Noise-free readings along an arc (d_iP changing smoothly) give an estimate near 0.
  CircleController clean(1, 15, Config("robust"));
  for (int i = 0; i < 300; ++i) clean.BandCommand(3.0 + 0.3 * std::sin(0.03 * i));
  EXPECT_LT(clean.NoiseEstimate(), 0.001);
}

// Rounds in which a robot outside the band goes straight, over `rounds` noisy readings (sigma 0.05)
// of `path`(round).
int StraightRounds(const CircleConfig& config, const std::function<double(int)>& path, int rounds) {
  CircleController robot(1, 15, config);
  Gaussian noise(11);
  int straight = 0;
  for (int i = 0; i < rounds; ++i) straight += robot.BandCommand(path(i) + 0.05 * noise()).turn == 0.0 ? 1 : 0;
  return straight;
}

TEST(Circle, RobustApproachTestWaitsOutTheNoise) {
  const auto orbit = [](int) { return 6.0; };                 // moving along a circle around P
  const auto closing = [](int i) { return 6.6 - 0.08 * i; };  // heading for P at 0.08 a round
  const CircleConfig robust = Config("robust");
  const CircleConfig oneRound = RobustWith("approach_noise_margin", 0.0);
  EXPECT_EQ(oneRound.approach_margin, 0.0);
  // With the one-round test, d_iP's noise (sqrt(2) sigma = 0.07) passes the 0.05 rate about one round in four.
  EXPECT_GT(StraightRounds(oneRound, orbit, 400), 60);
  EXPECT_LT(StraightRounds(robust, orbit, 400), 8);
  // A robot that really closes in (from 6.6 to 3.8 in 35 rounds) still goes straight most of the way.
  EXPECT_GT(StraightRounds(robust, closing, 35), 20);
}

TEST(Circle, RobustEdgeHysteresisScalesWithTheEstimatedNoise) {
  // Inside the band with sigma about 0.05, then two readings just past the outer edge (3.5): within
  // one estimated sigma of it, so the zone holds; with edge_noise_margin 0 it flips to (7).
  auto zoneAfterEdge = [](const CircleConfig& config, double sigma) {
    CircleController robot(1, 15, config);
    Gaussian noise(3);
    for (int i = 0; i < 400; ++i) robot.BandCommand(3.0 + sigma * noise());
    robot.BandCommand(3.53);
    robot.BandCommand(3.53);
    return robot.Zone();
  };
  EXPECT_EQ(zoneAfterEdge(Config("robust"), 0.05), BandZone::Band);
  EXPECT_EQ(zoneAfterEdge(RobustWith("edge_noise_margin", 0.0), 0.05), BandZone::Outer);
  // Noise-free, the margin is about 0 and the edge is where the paper puts it.
  EXPECT_EQ(zoneAfterEdge(Config("robust"), 0.0), BandZone::Outer);
}

// Payload of a part-2 circle message.
Message PartTwo(Uid sender, std::uint8_t flags, Uid a, Uid b, std::vector<std::pair<Uid, double>> nearest) {
  Message m;
  m.sender = sender;
  m.Append(static_cast<std::uint8_t>(WireKind::Circle));
  m.Append(flags);
  m.Append(static_cast<std::uint16_t>(a));
  m.Append(static_cast<std::uint16_t>(b));
  for (const auto& [uid, d] : nearest) {
    m.Append(static_cast<std::uint16_t>(uid));
    m.Append(QuantizeDistance(d));
  }
  return m;
}

constexpr std::uint8_t kInBand = 1, kPartTwo = 2, kHasLinks = 4, kConsistent = 8, kAware = 16;

// Robot 3 of 5 robots on a circle around P (3.0 away): 2 at 1.0 and 4 at 1.2, 1 and 5 farther.
StaticPerception RobotThreeOfFive() {
  StaticPerception p;
  p.self = 3;
  p.robot_count = 5;
  p.beacons = {{"P", 3.0}};
  p.distances = {{1, 1.9}, {2, 1.0}, {4, 1.2}, {5, 2.1}};
  return p;
}

TEST(Circle, FindsNeighboursFromListsThenLearnsFrontFromTheRipple) {
  // Robots 1..5 on a circle in counterclockwise order 1, 2, 3, 4, 5; robot 3 decides.
  // Robot 3's readings: 2 at 1.0, 4 at 1.2, 1 and 5 farther.
  const int n = 5;
  CircleController robot(3, n, Config("robust", n));
  StaticPerception p = RobotThreeOfFive();
  const std::uint8_t started = kInBand | kPartTwo;
  // Everyone already in part 2; robot 2's list says 1 is near 2 and 3 is near 2, 4 is far.
  auto inbox = [&](std::uint8_t flags2, Uid a2, Uid b2, std::uint8_t flags4, Uid a4, Uid b4) {
    return std::vector<Message>{
        PartTwo(1, started, 0, 0, {{2, 1.0}, {5, 1.1}}),
        PartTwo(2, flags2, a2, b2, {{3, 1.0}, {1, 1.0}, {4, 2.0}}),
        PartTwo(4, flags4, a4, b4, {{3, 1.2}, {5, 1.1}, {2, 2.0}}),
        PartTwo(5, started, 0, 0, {{4, 1.1}, {1, 1.1}}),
    };
  };
  p.inbox = inbox(started, 0, 0, started, 0, 0);
  robot.Decide(p);
  ASSERT_TRUE(robot.InPartTwo());
  const auto links = robot.Links();
  EXPECT_EQ(links.first, 2u);   // the nearest robot
  EXPECT_EQ(links.second, 4u);  // 1 is nearer than 4 but closer to 2 than to 3: same side
  EXPECT_FALSE(robot.Aware());
  // Neighbours answer with links that include robot 3: consistent after the grace rounds.
  const std::uint8_t linked = started | kHasLinks | kConsistent;
  p.inbox = inbox(linked, 1, 3, linked, 3, 5);
  robot.Decide(p);
  robot.Decide(p);
  EXPECT_TRUE(robot.Consistent());
  // Robot 4 knows its orientation: front 5, back 3. So robot 3's front is 4 and back is 2.
  p.inbox = inbox(linked, 1, 3, linked | kAware, 5, 3);
  const Decision decision = robot.Decide(p);
  EXPECT_TRUE(robot.Aware());
  EXPECT_EQ(robot.Links().first, 4u);
  EXPECT_EQ(robot.Links().second, 2u);
  EXPECT_EQ(decision.status, Status::Aware);
  // Spacing: the front gap (1.2) is larger than the back gap (1.0), so it keeps moving...
  EXPECT_GT(decision.command.speed, 0.0);
  // ...and stands for the round when the front gap is the smaller one.
  p.distances[4] = 0.8;
  EXPECT_DOUBLE_EQ(robot.Decide(p).command.speed, 0.0);
}

TEST(Circle, ALaterMessageFromTheSameSenderReplacesTheEarlierOne) {
  // The engine delivers one message per sender in sender order; a hand-made inbox may not.
  const int n = 5;
  const std::uint8_t started = kInBand | kPartTwo;
  const Message real = PartTwo(2, started, 0, 0, {{3, 1.0}, {1, 1.0}, {4, 2.0}});
  // This copy puts 4 next to 2, on 2's side of robot 3: 4 cannot be the second neighbour.
  const Message bogus = PartTwo(2, started, 0, 0, {{4, 0.5}, {3, 1.0}, {1, 1.0}});
  const std::vector<Message> others{PartTwo(1, started, 0, 0, {{2, 1.0}, {5, 1.1}}),
                                    PartTwo(4, started, 0, 0, {{3, 1.2}, {5, 1.1}, {2, 2.0}}),
                                    PartTwo(5, started, 0, 0, {{4, 1.1}, {1, 1.1}})};
  auto linksAfter = [&](std::vector<Message> inbox) {
    CircleController robot(3, n, Config("robust", n));
    StaticPerception p = RobotThreeOfFive();
    // A first round with longer lists fills the reused entries, which the second must not see.
    p.inbox = {PartTwo(1, kInBand, 0, 0, {{2, 0.1}, {3, 0.1}, {4, 0.1}, {5, 0.1}}),
               PartTwo(2, kInBand, 0, 0, {{1, 0.1}, {3, 0.1}, {4, 0.1}, {5, 0.1}})};
    robot.Decide(p);
    p.inbox = std::move(inbox);
    robot.Decide(p);
    return robot.Links();
  };
  std::vector<Message> ordered{others[0], real, others[1], others[2]};
  std::vector<Message> onlyBogus{others[0], bogus, others[1], others[2]};
  std::vector<Message> duplicated{others[2], bogus, others[0], real, others[1]};  // out of order, 2 twice
  const auto expected = linksAfter(ordered);
  EXPECT_EQ(expected, (std::pair<Uid, Uid>{2, 4}));
  EXPECT_NE(linksAfter(onlyBogus), expected) << "the bogus list must matter, or this test shows nothing";
  EXPECT_EQ(linksAfter(duplicated), expected);
}

TEST(Circle, SanityCheckRedoesLinksThatAreNotMutual) {
  const int n = 5;
  CircleController robot(3, n, Config("robust", n));
  StaticPerception p = RobotThreeOfFive();
  const std::uint8_t started = kInBand | kPartTwo;
  const std::uint8_t linked = started | kHasLinks;
  p.inbox = {PartTwo(2, started, 0, 0, {{3, 1.0}, {1, 1.0}}), PartTwo(4, started, 0, 0, {{3, 1.2}, {5, 1.1}})};
  robot.Decide(p);
  ASSERT_EQ(robot.Links().first, 2u);
  // Robot 4 lists 5 and 1 as its neighbours, not robot 3: inconsistent.
  p.inbox = {PartTwo(2, linked, 1, 3, {{3, 1.0}, {1, 1.0}}), PartTwo(4, linked, 5, 1, {{3, 1.2}, {5, 1.1}})};
  robot.Decide(p);
  robot.Decide(p);
  EXPECT_EQ(robot.Counters()[1].second, 1);  // one redo
  CircleController literal(3, n, Config("literal", n));
  p.inbox = {PartTwo(2, started, 0, 0, {{3, 1.0}, {1, 1.0}}), PartTwo(4, started, 0, 0, {{3, 1.2}, {5, 1.1}})};
  literal.Decide(p);
  p.inbox = {PartTwo(2, linked, 1, 3, {{3, 1.0}, {1, 1.0}}), PartTwo(4, linked, 5, 1, {{3, 1.2}, {5, 1.1}})};
  literal.Decide(p);
  literal.Decide(p);
  EXPECT_EQ(literal.Counters()[1].second, 0);  // literal never redoes
}

// Robot 3 of 5 with links 2 and 4, found and confirmed as in the ripple test above; then
// `change` alters the scene and robot 3 decides `rounds` more rounds. Returns its redos.
std::int64_t RedosAfter(const std::string& variant, int rounds,
                        const std::function<void(StaticPerception&, double& twoFromFour)>& change) {
  const int n = 5;
  CircleController robot(3, n, Config(variant, n));
  StaticPerception p = RobotThreeOfFive();
  double twoFromFour = 2.0;
  const std::uint8_t started = kInBand | kPartTwo;
  const std::uint8_t linked = started | kHasLinks | kConsistent;
  auto inbox = [&](std::uint8_t flags, bool links) {
    return std::vector<Message>{
        PartTwo(1, started, 0, 0, {{2, 1.0}, {5, 1.1}}),
        PartTwo(2, flags, links ? 1 : 0, links ? 3 : 0, {{3, 1.0}, {1, 1.0}, {4, twoFromFour}}),
        PartTwo(4, flags, links ? 3 : 0, links ? 5 : 0, {{3, 1.2}, {5, 1.1}, {2, twoFromFour}}),
        PartTwo(5, started, 0, 0, {{4, 1.1}, {1, 1.1}}),
    };
  };
  p.inbox = inbox(started, false);
  robot.Decide(p);
  EXPECT_EQ(robot.Links(), std::make_pair(Uid{2}, Uid{4}));
  p.inbox = inbox(linked, true);
  robot.Decide(p);
  robot.Decide(p);
  robot.Decide(p);
  EXPECT_EQ(robot.Counters()[1].second, 0);  // mutual and consistent with the geometry: kept
  change(p, twoFromFour);
  p.inbox = inbox(linked, true);
  for (int i = 0; i < rounds; ++i) robot.Decide(p);
  return robot.Counters()[1].second;
}

TEST(Circle, GeometryCheckRedoesLinksTheReadingsContradict) {
  // The links stay mutual (the sanity check is content), but robot 5 is now the nearest.
  const auto fiveCloses = [](StaticPerception& p, double&) { p.distances[5] = 0.5; };
  EXPECT_EQ(RedosAfter("robust", 2, fiveCloses), 0);  // not yet: 3 rounds running
  EXPECT_EQ(RedosAfter("robust", 3, fiveCloses), 1);
  EXPECT_EQ(RedosAfter("literal", 10, fiveCloses), 0);  // the paper trusts links as found
  // Robots 2 and 4 list each other at 0.5, nearer than 4 is to robot 3: both on one side.
  const auto oneSide = [](StaticPerception&, double& twoFromFour) { twoFromFour = 0.5; };
  EXPECT_EQ(RedosAfter("robust", 3, oneSide), 1);
  // The robust change alone switched off.
  CircleConfig off = Config("robust");
  EXPECT_EQ(off.geometry_rounds, 3);
  const BehaviorInfo* info = FindBehavior("circle");
  ControllerContext context;
  context.robot_count = 15;
  EXPECT_EQ(MakeCircleConfig(context, ResolveParams(info->params, {{"geometry_check_rounds", std::int64_t{0}}}))
                .geometry_rounds,
            0);
}

TEST(Circle, ProbingRobotStandsAndTellsFrontFromBack) {
  const int n = 3;
  CircleController robot(1, n, Config("robust", n));
  StaticPerception p;
  p.self = 1;
  p.robot_count = n;
  p.beacons = {{"P", 3.0}};
  p.distances = {{2, 1.0}, {3, 1.5}};
  const std::uint8_t started = kInBand | kPartTwo;
  const std::uint8_t linked = started | kHasLinks | kConsistent;
  p.inbox = {PartTwo(2, started, 0, 0, {{1, 1.0}, {3, 1.8}}), PartTwo(3, started, 0, 0, {{1, 1.5}, {2, 1.8}})};
  robot.Decide(p);
  p.inbox = {PartTwo(2, linked, 1, 3, {{1, 1.0}}), PartTwo(3, linked, 1, 2, {{1, 1.5}})};
  robot.Decide(p);
  const Decision probe = robot.Decide(p);  // robot 1 is the lowest linked, unaware UID: it probes
  EXPECT_TRUE(robot.Probing());
  EXPECT_DOUBLE_EQ(probe.command.speed, 0.0);
  EXPECT_EQ(probe.status, Status::Unaware);
  // While it stands, robot 3 pulls away (front) and robot 2 closes in (back).
  for (int i = 1; i <= 5; ++i) {
    p.distances = {{2, 1.0 - 0.1 * i}, {3, 1.5 + 0.1 * i}};
    robot.Decide(p);
  }
  EXPECT_TRUE(robot.Aware());
  EXPECT_EQ(robot.Links().first, 3u);
  EXPECT_EQ(robot.Links().second, 2u);
}

// Robot 3 of 5, aware (front 4, back 2) as in the ripple test, leaves the band and comes back; the
// round it re-enters it stands for spacing (front gap 0.8 < back gap 1.0). Returns its turn in the
// next round, when it drives again.
double TurnAfterAStandOnEntry(const CircleConfig& config) {
  const int n = 5;
  CircleController robot(3, n, config);
  // A while in the band with exact readings first: the noise estimate then stays near 0 through the
  // excursion below (early on it is a plain mean, which one 0.4 jump would inflate).
  for (int i = 0; i < 40; ++i) robot.BandCommand(3.0);
  StaticPerception p = RobotThreeOfFive();
  const std::uint8_t started = kInBand | kPartTwo;
  const std::uint8_t linked = started | kHasLinks | kConsistent;
  auto inbox = [&](std::uint8_t flags4) {
    return std::vector<Message>{
        PartTwo(1, started, 0, 0, {{2, 1.0}, {5, 1.1}}),
        PartTwo(2, linked, 1, 3, {{3, 1.0}, {1, 1.0}, {4, 2.0}}),
        PartTwo(4, flags4, 5, 3, {{3, 1.2}, {5, 1.1}, {2, 2.0}}),
        PartTwo(5, started, 0, 0, {{4, 1.1}, {1, 1.1}}),
    };
  };
  p.inbox = inbox(started);
  robot.Decide(p);
  p.inbox = inbox(linked);
  robot.Decide(p);
  robot.Decide(p);
  p.inbox = inbox(linked | kAware);
  robot.Decide(p);
  EXPECT_TRUE(robot.Aware());
  EXPECT_EQ(robot.Links(), std::make_pair(Uid{4}, Uid{2}));
  p.beacons = {{"P", 3.6}};  // out past the outer edge for longer than a graze: (7)
  for (int i = 0; i < 4; ++i) robot.Decide(p);
  EXPECT_EQ(robot.Zone(), BandZone::Outer);
  p.beacons = {{"P", 3.2}};
  robot.Decide(p);       // back in the band: one reading, not yet in force
  p.distances[4] = 0.8;  // the front gap is now the smaller one
  const Decision entry = robot.Decide(p);
  EXPECT_EQ(robot.Zone(), BandZone::Band);
  EXPECT_DOUBLE_EQ(entry.command.speed, 0.0);  // stands in the round memory rule 1 turns
  p.distances[4] = 1.2;
  const Decision next = robot.Decide(p);
  EXPECT_GT(next.command.speed, 0.0);
  return next.command.turn;
}

TEST(Circle, RobustMakesTheEntryTurnAStandSwallowed) {
  const CircleConfig robust = Config("robust", 5);
  EXPECT_NEAR(TurnAfterAStandOnEntry(robust), -robust.max_turn, 1e-12);  // the hard right, one round late
  // Without the change the entry turn is lost: the robot drives on with the circle's own turn.
  ControllerContext context;
  context.robot_count = 5;
  const CircleConfig off =
      MakeCircleConfig(context, ResolveParams(FindBehavior("circle")->params, {{"hold_entry_turn", false}}));
  EXPECT_NEAR(TurnAfterAStandOnEntry(off), off.speed / off.radius, 1e-12);
}

TEST(Circle, RefusesARadioCapTooSmallForPartTwo) {
  CircleConfig config = Config("robust");
  config.max_bytes = 8;
  EXPECT_THROW(CircleController(1, 15, config), std::length_error);
}

}  // namespace
}  // namespace bristle
