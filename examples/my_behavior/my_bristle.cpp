// SPDX-License-Identifier: MIT
// my-bristle: the whole bristle command line with one behavior of our own, "approach" (the
// README's Approach controller with parameters) and its evaluator. docs/extending.md walks through it.
#include <bristle/cli/main.h>

#include <algorithm>
#include <memory>
#include <optional>
#include <vector>

namespace {

// A robot drives forward and turns while its noisy distance to the target robot grows; the target
// itself stands still. Members are the robot's memory.
class Approach final : public bristle::Controller {
 public:
  Approach(bristle::Uid target, double speed, double turn) : m_target(target), m_speed(speed), m_turn(turn) {}

  bristle::Decision Decide(const bristle::Perception& p) override {
    if (p.Self() == m_target) return {{0.0, 0.0}, bristle::Status::Leader};
    const auto d = p.Distance(m_target);  // noisy distance to the target, if readable
    const bool rising = d && m_last && *d > *m_last;
    m_last = d;
    if (rising) ++m_turns;
    return {{m_speed, rising ? m_turn : 0.0}, bristle::Status::Searching};
  }
  std::vector<std::pair<std::string, std::int64_t>> Counters() const override { return {{"turns", m_turns}}; }
  std::optional<std::size_t> StateBytes() const override { return sizeof(m_last) + sizeof(m_turns); }

 private:
  bristle::Uid m_target;
  double m_speed;
  double m_turn;
  std::optional<double> m_last;
  std::int64_t m_turns = 0;
};

// Success: every robot is within `radius` of the target (true distances, the global view).
class ApproachEvaluator final : public bristle::Evaluator {
 public:
  ApproachEvaluator(bristle::Uid target, double radius) : m_target(target), m_radius(radius) {}

  void OnRound(const bristle::World& world) override {
    double sum = 0.0;
    double largest = 0.0;
    for (const bristle::RobotState& robot : world.Robots()) {
      if (robot.uid == m_target) continue;
      const double d = world.TrueDistance(robot.uid, m_target);
      sum += d;
      largest = std::max(largest, d);
    }
    m_mean = sum / static_cast<double>(std::max<std::size_t>(1, world.Robots().size() - 1));
    m_max = largest;
    if (!m_round && largest <= m_radius) m_round = world.Round();
  }
  bool WantsStop() const override { return m_round.has_value(); }
  bristle::Outcome Result() const override {
    bristle::Outcome outcome;
    outcome.success = m_round.has_value();
    outcome.success_round = m_round;
    outcome.metrics = {{"mean_distance", m_mean}, {"max_distance", m_max}};
    return outcome;
  }

 private:
  bristle::Uid m_target;
  double m_radius;
  double m_mean = 0.0;
  double m_max = 0.0;
  std::optional<std::int64_t> m_round;
};

bristle::BehaviorEntry ApproachEntry() {
  bristle::BehaviorEntry entry;
  entry.info.name = "approach";
  entry.info.summary = "drive forward, turn while the distance to the target robot grows";
  entry.info.params = {
      {"target", bristle::ParamType::Int, std::int64_t{1}, 1, 1e6, {}, "UID of the robot to approach; it stands still"},
      {"speed",
       bristle::ParamType::Real,
       0.1,
       0.0,
       0.1,
       {},
       "forward step per round (room units; 0.1 is the robot's most)"},
      {"turn",
       bristle::ParamType::Real,
       0.17,
       0.0,
       0.1745,
       {},
       "turn per round while the distance grows (radians; 10 deg most)"},
      {"radius",
       bristle::ParamType::Real,
       2.0,
       0.0,
       100.0,
       {},
       "success: every robot this close to the target (room units)"},
  };
  entry.info.make = [](const bristle::ControllerContext& context,
                       const bristle::Params& params) -> std::unique_ptr<bristle::Controller> {
    (void)context;
    return std::make_unique<Approach>(static_cast<bristle::Uid>(params.Int("target")), params.Real("speed"),
                                      params.Real("turn"));
  };
  entry.evaluator = [](const bristle::Params& params,
                       const bristle::WorldDef& world) -> std::unique_ptr<bristle::Evaluator> {
    (void)world;
    return std::make_unique<ApproachEvaluator>(static_cast<bristle::Uid>(params.Int("target")), params.Real("radius"));
  };
  entry.main_metric = "mean_distance";
  return entry;
}

}  // namespace

int main(int argc, char** argv) { return bristle::cli::Main(argc, argv, {ApproachEntry()}); }
