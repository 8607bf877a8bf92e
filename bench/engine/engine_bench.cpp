// SPDX-License-Identifier: MIT
// Round throughput against the physics limit (issue: performance; docs/performance.md).
//   FullRound/<behavior>/<n>          a World stepped round by round with a registered behavior,
//                                     all-pairs sensing and radio (room 10 for n <= 20, else density 0.4)
//   BM_PhysicsAlone/<n>               the same bodies, joints, substeps and forces in bare Box2D, same room
//   FullRound/<behavior>_range/<n>    sensing and radio range 1.0, room grown to the paper's density (0.15)
//   BM_PhysicsAloneRange/<n>          bare Box2D in that grown room
// Report robot-rounds per second (items_per_second) and the full / physics ratio from one run.
#include <benchmark/benchmark.h>
#include <box2d/box2d.h>

#include <cmath>
#include <numbers>

#include "bristle/behaviors/registry.h"
#include "bristle/engine/world.h"

namespace {

// The paper's density: 15 robots in a 10 x 10 room.
constexpr double kPaperDensity = 15.0 / 100.0;

double RoomFor(int n, double density) { return std::max(10.0, std::sqrt(n / density)); }

std::unique_ptr<bristle::World> MakeWorld(const std::string& behavior, int n, double room, double range) {
  bristle::WorldDef def;
  def.room_size = room;
  def.sensing.range = range;
  def.radio.range = range;
  def.beacons.push_back({"P", room / 2.0, room / 2.0, 0.0, 0.0});
  const bristle::BehaviorInfo* info = bristle::FindBehavior(behavior);
  if (info == nullptr) return nullptr;
  std::map<std::string, bristle::ParamValue, std::less<>> given;
  if (behavior == "scripted") given["turn_deg"] = 4.0;  // wandering circles that meet each other
  const bristle::Params params = bristle::ResolveParams(info->params, given);
  const auto poses = bristle::RandomPlacement(def, n, 1);
  return std::make_unique<bristle::World>(def, poses, [&](const bristle::ControllerContext& context) {
    return info->make(context, params);
  });
}

void FullRound(benchmark::State& state, const std::string& behavior, double range) {
  const int n = static_cast<int>(state.range(0));
  const double room = range > 0.0 ? RoomFor(n, kPaperDensity) : RoomFor(n, n <= 20 ? kPaperDensity : 0.4 / 0.05);
  auto world = MakeWorld(behavior, n, range > 0.0 ? room : (n <= 20 ? 10.0 : std::sqrt(n / 0.4)), range);
  if (!world) {
    state.SkipWithError("behavior not registered");
    return;
  }
  for (int warm = 0; warm < 5; ++warm) world->Step();
  for (auto _ : state) world->Step();
  state.SetItemsProcessed(state.iterations() * n);
}

// Bare Box2D: walls, n circles tied by friction joints to kinematic control bodies moving at a
// wandering command, the same substeps, iterations, caps and scaling as the engine.
void PhysicsAlone(benchmark::State& state, double room) {
  const int n = static_cast<int>(state.range(0));
  const bristle::WorldDef def;
  bristle::WorldDef placed = def;
  placed.room_size = room;
  const auto poses = bristle::RandomPlacement(placed, n, 1);
  constexpr float kScale = 4.0F;
  b2World world(b2Vec2(0.0F, 0.0F));
  world.SetAllowSleeping(false);
  const auto size = static_cast<float>(room) * kScale;
  const struct { float cx, cy, hw, hh; } walls[] = {{-2, size / 2, 2, size / 2 + 4}, {size + 2, size / 2, 2, size / 2 + 4},
                                                    {size / 2, -2, size / 2 + 4, 2}, {size / 2, size + 2, size / 2 + 4, 2}};
  for (const auto& w : walls) {
    b2BodyDef wall_def;
    wall_def.position.Set(w.cx, w.cy);
    b2PolygonShape box;
    box.SetAsBox(w.hw, w.hh);
    world.CreateBody(&wall_def)->CreateFixture(&box, 0.0F);
  }
  std::vector<b2Body*> bodies, controls;
  const float radius = 0.125F * kScale;
  for (const auto& pose : poses) {
    b2BodyDef body_def;
    body_def.type = b2_dynamicBody;
    body_def.position.Set(static_cast<float>(pose.x) * kScale, static_cast<float>(pose.y) * kScale);
    body_def.angle = static_cast<float>(pose.heading);
    b2Body* body = world.CreateBody(&body_def);
    b2CircleShape circle;
    circle.m_radius = radius;
    b2FixtureDef fixture;
    fixture.shape = &circle;
    fixture.density = 1.0F / (std::numbers::pi_v<float> * radius * radius);
    fixture.friction = 0.1F;
    body->CreateFixture(&fixture);
    b2BodyDef control_def;
    control_def.type = b2_kinematicBody;
    control_def.position = body_def.position;
    b2Body* control = world.CreateBody(&control_def);
    b2FrictionJointDef joint;
    joint.bodyA = control;
    joint.bodyB = body;
    joint.maxForce = static_cast<float>(def.physics.drive_force) * kScale;
    joint.maxTorque = static_cast<float>(def.physics.drive_torque) * kScale * kScale;
    world.CreateJoint(&joint);
    bodies.push_back(body);
    controls.push_back(control);
  }
  const float dt = 1.0F / static_cast<float>(def.physics.substeps);
  const float turn = static_cast<float>(4.0 * std::numbers::pi / 180.0);
  for (auto _ : state) {
    for (int step = 0; step < def.physics.substeps; ++step) {
      for (std::size_t i = 0; i < bodies.size(); ++i) {
        const float heading = bodies[i]->GetAngle() + 0.5F * turn * dt;
        controls[i]->SetLinearVelocity(0.4F * b2Vec2(std::cos(heading), std::sin(heading)));
        controls[i]->SetAngularVelocity(turn);
      }
      world.Step(dt, def.physics.velocity_iterations, def.physics.position_iterations);
      for (b2Body* body : bodies) {
        const b2Vec2 forward(std::cos(body->GetAngle()), std::sin(body->GetAngle()));
        const float along = b2Dot(body->GetLinearVelocity(), forward);
        if (along < 0.0F) body->SetLinearVelocity(body->GetLinearVelocity() - along * forward);
      }
    }
  }
  state.SetItemsProcessed(state.iterations() * n);
}

void BM_PhysicsAlone(benchmark::State& state) {
  const auto n = static_cast<double>(state.range(0));
  PhysicsAlone(state, n <= 20 ? 10.0 : std::sqrt(n / 0.4));
}

void BM_PhysicsAloneRange(benchmark::State& state) {
  PhysicsAlone(state, RoomFor(static_cast<int>(state.range(0)), kPaperDensity));
}

void PaperSizes(benchmark::internal::Benchmark* b) {
  for (const int n : {8, 15, 20, 1000}) b->Arg(n);
  b->Unit(benchmark::kMicrosecond);
}

void ScalingSizes(benchmark::internal::Benchmark* b) {
  for (const int n : {100, 300, 1000, 3000, 10000}) b->Arg(n);
  b->Unit(benchmark::kMillisecond);
}

}  // namespace

// Paper sizes and n = 1,000, all-pairs.
BENCHMARK(BM_PhysicsAlone)->Apply(PaperSizes);
BENCHMARK_CAPTURE(FullRound, scripted, std::string("scripted"), 0.0)->Apply(PaperSizes);
BENCHMARK_CAPTURE(FullRound, rendezvous_leader, std::string("rendezvous_leader"), 0.0)->Apply(PaperSizes);
BENCHMARK_CAPTURE(FullRound, follow_leader, std::string("follow_leader"), 0.0)->Apply(PaperSizes);
BENCHMARK_CAPTURE(FullRound, circle, std::string("circle"), 0.0)->Apply(PaperSizes);
BENCHMARK_CAPTURE(FullRound, com_rendezvous, std::string("com_rendezvous"), 0.0)->Apply(PaperSizes);
// All-pairs scaling (scripted robots read nothing; follow_leader parses every inbox message).
BENCHMARK(BM_PhysicsAlone)->Arg(100)->Arg(300)->Arg(3000)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(FullRound, scripted_allpairs, std::string("scripted"), 0.0)->Apply(ScalingSizes);
BENCHMARK_CAPTURE(FullRound, rendezvous_leader_allpairs, std::string("rendezvous_leader"), 0.0)->Apply(ScalingSizes);
BENCHMARK_CAPTURE(FullRound, follow_leader_allpairs, std::string("follow_leader"), 0.0)
    ->Arg(100)->Arg(300)->Arg(1000)->Arg(3000)->Unit(benchmark::kMillisecond);
// Range 1.0 at the paper's density: the scaling runs and n = 10,000 for every behavior.
BENCHMARK(BM_PhysicsAloneRange)->Apply(ScalingSizes);
BENCHMARK_CAPTURE(FullRound, scripted_range, std::string("scripted"), 1.0)->Apply(ScalingSizes);
BENCHMARK_CAPTURE(FullRound, rendezvous_leader_range, std::string("rendezvous_leader"), 1.0)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(FullRound, follow_leader_range, std::string("follow_leader"), 1.0)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(FullRound, circle_range, std::string("circle"), 1.0)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(FullRound, com_rendezvous_range, std::string("com_rendezvous"), 1.0)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
