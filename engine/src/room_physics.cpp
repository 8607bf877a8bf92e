// SPDX-License-Identifier: MIT
// The car force model on top of Box2D 2.4.
//
// Motion model (ARGoS's 2D dynamics approach). Each robot has a kinematic "control
// body" moving with the commanded velocity and a Box2D friction joint tying the robot
// to it. The joint makes the robot track the command with a capped force and torque
// (the bristles' grip, PhysicsDef::drive_force / drive_torque). The cap is what makes
// contacts behave as the paper says: into a wall or robot the contact wins and motion
// stops; along it and in rotation the joint keeps tracking. A robot commanded to stand
// still tracks zero velocity with the cap times ground_friction, solved in the same
// constraint pass as the contact, so one driving robot cannot shove it (a stalemate,
// not a creep). Bristles do not slide backwards: after every substep the velocity
// component against the robot's heading is removed.
//
// Defaults, measured (tests/engine and a probe of 400 robots x 200 rounds, 2026-12-13):
//   substeps  back-slide of a robot hit head-on  shove after 56 rounds  400-robot cost
//       5           0.0133                         0.0144                 1.0x
//      10           0.0006                         0.0006                 1.7x
//      20           0.0001                         0.0001                 3.4x
// (ground_friction 2, 8 velocity iterations). With ground_friction 1 the impact of a
// driving robot adds to its drive and the pusher wins (2.6 shoved in 56 rounds); 1.5
// and above hold. Ten substeps are the cheapest setting inside the 1e-3 back-slide and
// 0.02 shove limits; the commanded arc is met to 0.1% of a step at every setting.
#include "room_physics.h"

#include <box2d/b2_timer.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <numbers>

#include "bristle/engine/contacts.h"
#include "bristle/engine/noise.h"

namespace bristle::detail {
namespace {

// Walls are boxes this thick (room units) outside the room, so nothing tunnels through them.
constexpr double kWallThickness = 1.0;

// The control body's velocity for one substep of `command` from heading `angle` (radians): along
// the heading at the middle of the substep, so the polygon of substeps follows the commanded arc
// to second order.
b2Vec2 ControlVelocity(float angle, const Command& command, double dt) {
  const double heading = angle + 0.5 * command.turn * dt;
  const double speed = command.speed * kMetersPerUnit;
  return {static_cast<float>(speed * std::cos(heading)), static_cast<float>(speed * std::sin(heading))};
}

// `velocity` without its component against `forward` (the robot's heading as a unit vector).
b2Vec2 WithoutBackslide(b2Vec2 velocity, b2Vec2 forward) {
  const float along = b2Dot(velocity, forward);
  return along < 0.0F ? velocity - along * forward : velocity;
}

}  // namespace

// Nothing here applies a force or torque (the drive is a joint or a velocity), so every body's
// accumulated force stays zero and Box2D's walk over all bodies after each step to clear it is
// skipped: the same bits, one pass over 10,000 bodies fewer per substep.
RoomPhysics::RoomPhysics() {
  m_world.SetAllowSleeping(false);
  m_world.SetAutoClearForces(false);
}

void RoomPhysics::Populate(const WorldDef& def, std::span<const Pose> poses) {
  m_room = def.room_size;
  m_diameter = def.robot.diameter;
  BuildWalls(def);
  m_bodies.reserve(poses.size());
  m_controls.reserve(poses.size());
  m_joints.reserve(poses.size());
  m_maxForce.reserve(poses.size());
  m_maxTorque.reserve(poses.size());
  for (const Pose& pose : poses) AddRobot(def, pose);
}

Pose RoomPhysics::PoseOf(std::size_t i) const {
  const b2Vec2 p = m_bodies[i]->GetPosition();
  return {p.x / kMetersPerUnit, p.y / kMetersPerUnit, m_bodies[i]->GetAngle()};
}

void RoomPhysics::BuildWalls(const WorldDef& def) {
  const double size = def.room_size;
  const double t = kWallThickness;
  struct WallBox {
    WallSide side;
    double cx, cy, half_w, half_h;
  };
  const WallBox walls[] = {
      {WallSide::Left, -t / 2.0, size / 2.0, t / 2.0, size / 2.0 + t},
      {WallSide::Right, size + t / 2.0, size / 2.0, t / 2.0, size / 2.0 + t},
      {WallSide::Bottom, size / 2.0, -t / 2.0, size / 2.0 + t, t / 2.0},
      {WallSide::Top, size / 2.0, size + t / 2.0, size / 2.0 + t, t / 2.0},
  };
  for (const WallBox& wall : walls) {
    b2BodyDef body_def;
    body_def.type = b2_staticBody;
    body_def.position = ToBox2d(wall.cx, wall.cy);
    b2Body* body = m_world.CreateBody(&body_def);
    b2PolygonShape box;
    box.SetAsBox(static_cast<float>(wall.half_w * kMetersPerUnit), static_cast<float>(wall.half_h * kMetersPerUnit));
    b2FixtureDef fixture;
    fixture.shape = &box;
    fixture.friction = static_cast<float>(def.physics.contact_friction);
    fixture.restitution = 0.0F;
    fixture.userData.pointer = kWallTag | static_cast<std::uintptr_t>(wall.side);
    body->CreateFixture(&fixture);
  }
}

void RoomPhysics::AddRobot(const WorldDef& def, const Pose& pose) {
  const double r = def.robot.diameter / 2.0;
  b2BodyDef body_def;
  body_def.type = b2_dynamicBody;
  body_def.position = ToBox2d(pose.x, pose.y);
  body_def.angle = static_cast<float>(pose.heading);
  body_def.allowSleep = false;  // controllers change commands every round; sleeping bodies would miss them
  b2Body* body = m_world.CreateBody(&body_def);
  b2CircleShape circle;
  circle.m_radius = static_cast<float>(r * kMetersPerUnit);
  b2FixtureDef fixture;
  fixture.shape = &circle;
  // Density for a mass of exactly 1, so forces in the definitions read as accelerations.
  fixture.density = static_cast<float>(1.0 / (std::numbers::pi * circle.m_radius * circle.m_radius));
  fixture.friction = static_cast<float>(def.physics.contact_friction);
  fixture.restitution = 0.0F;
  fixture.userData.pointer = m_bodies.size() + 1;
  body->CreateFixture(&fixture);

  m_bodies.push_back(body);
  m_controls.push_back(nullptr);
  m_joints.push_back(nullptr);
  m_maxForce.push_back(0.0F);
  m_maxTorque.push_back(0.0F);
  if (!def.physics.lazy_joints) Attach(m_bodies.size() - 1);
}

// Gives robot `i` its kinematic control body, on the robot, and the friction joint that ties the
// two with this round's caps.
void RoomPhysics::Attach(std::size_t i) {
  b2BodyDef control_def;
  control_def.type = b2_kinematicBody;
  control_def.position = m_bodies[i]->GetPosition();
  control_def.angle = m_bodies[i]->GetAngle();
  m_controls[i] = m_world.CreateBody(&control_def);
  b2FrictionJointDef joint_def;
  joint_def.bodyA = m_controls[i];
  joint_def.bodyB = m_bodies[i];
  joint_def.localAnchorA.SetZero();
  joint_def.localAnchorB.SetZero();
  joint_def.collideConnected = false;
  m_joints[i] = static_cast<b2FrictionJoint*>(m_world.CreateJoint(&joint_def));
  m_joints[i]->SetMaxForce(m_maxForce[i]);
  m_joints[i]->SetMaxTorque(m_maxTorque[i]);
}

// Removes robot `i`'s control body and with it the joint (physics.lazy_joints): Box2D's every
// step walks all its bodies, so one not needed is better gone than asleep.
void RoomPhysics::Detach(std::size_t i) {
  m_world.DestroyBody(m_controls[i]);
  m_controls[i] = nullptr;
  m_joints[i] = nullptr;
}

// physics.lazy_joints: a robot Box2D steps has its joint only while something is about to touch
// it. Box2D's narrow phase, at the start of the coming substep, decides which of a robot's
// contacts touch from the positions it has now, and it only solves touching contacts: a robot
// whose contacts (pairs of overlapping fat bounding boxes) all have a gap of at least kAttachGap
// is alone in its island for the substep. There the joint's 8 velocity iterations come to its
// clamped impulse towards the command, which DriveAlone applies in closed form, so the joint's
// cost is only paid where a contact can couple it to something. A joint is kept until every gap
// is kKeepGap or more, so robots grazing at the threshold do not make and drop joints each substep.
void RoomPhysics::MatchJoints() {
  // Bodies moved outside a step (a landed free robot) get their contacts at the next step's
  // start; make them now so the test below sees them. Without such moves this finds nothing.
  // The manager is the world's own non-const member; b2World only hands out a const view of it.
  // NOLINTNEXTLINE(cppcoreguidelines-pro-type-const-cast)
  auto& contacts = const_cast<b2ContactManager&>(m_world.GetContactManager());
  contacts.FindNewContacts();
  // Gaps in metres. The narrow phase sees the same positions, so any positive gap would do; 0.02
  // is what two robots driving head-on close in one substep, so a joint is usually made a substep
  // before the touch and, as by default, enters it with the impulse of a lone solve to warm-start.
  constexpr float kAttachGap = 0.02F * kMetersPerUnit;
  constexpr float kKeepGap = 0.05F * kMetersPerUnit;
  const auto radius = static_cast<float>(0.5 * m_diameter * kMetersPerUnit);
  const auto room = static_cast<float>(m_room * kMetersPerUnit);
  for (const std::size_t i : m_active) {
    const b2Vec2 p = m_bodies[i]->GetPosition();
    float gap = kKeepGap;  // the smallest gap to anything it has a contact with, up to kKeepGap
    for (const b2ContactEdge* edge = m_bodies[i]->GetContactList(); edge != nullptr; edge = edge->next) {
      // Walls are the only static bodies: take the nearest wall, whichever this contact is with.
      const float to = edge->other->GetType() == b2_staticBody
                           ? std::min({p.x, p.y, room - p.x, room - p.y}) - radius
                           : b2Distance(p, edge->other->GetPosition()) - 2.0F * radius;
      gap = std::min(gap, to);
    }
    if (m_joints[i] == nullptr) {
      if (gap < kAttachGap) Attach(i);
    } else if (gap >= kKeepGap) {
      Detach(i);
    }
  }
}

void RoomPhysics::Round(const PhysicsDef& physics, std::span<const Command> commands) {
  const double dt = 1.0 / physics.substeps;  // one round is one Box2D second
  const auto force = static_cast<float>(physics.drive_force * kMetersPerUnit);
  const auto torque = static_cast<float>(physics.drive_torque * kMetersPerUnit * kMetersPerUnit);
  const auto hold = static_cast<float>(physics.ground_friction);
  const std::size_t count = m_bodies.size();
  for (std::size_t i = 0; i < count; ++i) {
    const bool standing = commands[i].speed == 0.0;
    m_maxForce[i] = standing ? force * hold : force;
    m_maxTorque[i] = standing && commands[i].turn == 0.0 ? torque * hold : torque;
    if (m_joints[i] != nullptr) {
      m_joints[i]->SetMaxForce(m_maxForce[i]);
      m_joints[i]->SetMaxTorque(m_maxTorque[i]);
    }
    // The control body's position is irrelevant to the joint (anchors at the centres);
    // keeping it on the robot avoids float drift over very long runs.
    if (m_controls[i] != nullptr) m_controls[i]->SetTransform(m_bodies[i]->GetPosition(), m_bodies[i]->GetAngle());
  }
  m_active.clear();
  if (physics.adaptive_substeps) {
    SplitFree(commands);
  } else {
    for (std::size_t i = 0; i < count; ++i) m_active.push_back(i);
  }
  const auto h = static_cast<float>(dt);
  for (int step = 0; step < physics.substeps; ++step) {
    if (physics.lazy_joints) MatchJoints();
    for (const std::size_t i : m_active) {
      b2Body* body = m_bodies[i];
      if (m_joints[i] == nullptr) {
        Motion motion{body->GetAngle(), body->GetLinearVelocity(), body->GetAngularVelocity()};
        DriveAlone(motion, commands[i], i, dt);
        body->SetLinearVelocity(motion.velocity);
        body->SetAngularVelocity(motion.spin);
        continue;
      }
      m_controls[i]->SetLinearVelocity(ControlVelocity(body->GetAngle(), commands[i], dt));
      m_controls[i]->SetAngularVelocity(static_cast<float>(commands[i].turn));
    }
    m_world.Step(h, physics.velocity_iterations, physics.position_iterations);
    if (physics.lazy_joints) CountLazyMisses();
    if (physics.no_reverse) Ratchet();
    if (!m_free.empty()) AdvanceFree(physics.no_reverse, commands, dt);
  }
  LandFree();
}

// A robot stepped without its joint must not have touched anything in the substep (MatchJoints);
// counted, not assumed, so tests can hold Box2D to it.
void RoomPhysics::CountLazyMisses() {
  for (const std::size_t i : m_active) {
    if (m_joints[i] != nullptr) continue;
    for (const b2ContactEdge* edge = m_bodies[i]->GetContactList(); edge != nullptr; edge = edge->next) {
      if (edge->contact->IsTouching()) {
        ++m_lazyMisses;
        break;
      }
    }
  }
}

// What robot `i`'s friction joint does to `motion` in one substep of `dt` seconds when the robot
// is alone in its Box2D island: the velocity moves towards the command by at most the joint's cap
// (the joint's accumulated impulse, clamped, whatever the iteration count).
void RoomPhysics::DriveAlone(Motion& motion, const Command& command, std::size_t i, double dt) const {
  const auto h = static_cast<float>(dt);
  const b2Body* body = m_bodies[i];
  const float max_spin_impulse = h * m_maxTorque[i];
  const float inertia = body->GetInertia();
  const float spin_impulse =
      std::clamp(inertia * (static_cast<float>(command.turn) - motion.spin), -max_spin_impulse, max_spin_impulse);
  motion.spin += spin_impulse / inertia;
  const float mass = body->GetMass();
  b2Vec2 impulse = mass * (ControlVelocity(motion.angle, command, dt) - motion.velocity);
  const float max_impulse = h * m_maxForce[i];
  if (impulse.LengthSquared() > max_impulse * max_impulse) {
    impulse.Normalize();
    impulse *= max_impulse;
  }
  motion.velocity += (1.0F / mass) * impulse;
}

// Marks as free every robot that nothing can touch this round: no wall within its radius plus
// the round's reach, and no other robot within two radii plus twice the reach, where the reach
// is what the fastest robot can cover in the round (its command or its present speed), plus
// m_freeMargin. A free robot that is touched anyway is a miss (AdvanceFree). Free
// robots and their control bodies sleep in Box2D for the round, so its substeps skip them.
void RoomPhysics::SplitFree(std::span<const Command> commands) {
  const std::size_t count = m_bodies.size();
  m_x.resize(count);
  m_y.resize(count);
  double reach = 0.0;
  for (std::size_t i = 0; i < count; ++i) {
    const b2Vec2 p = m_bodies[i]->GetPosition();
    m_x[i] = p.x / kMetersPerUnit;
    m_y[i] = p.y / kMetersPerUnit;
    const double speed = m_bodies[i]->GetLinearVelocity().Length() / kMetersPerUnit;  // room units a round
    reach = std::max({reach, commands[i].speed, speed});
  }
  const double pair_cut = m_diameter + 2.0 * reach + m_freeMargin;
  const double wall_cut = 0.5 * m_diameter + reach + m_freeMargin;
  m_grid.Reset(m_room, pair_cut);
  m_grid.Build(m_x, m_y);
  for (std::size_t i = 0; i < count; ++i) {
    const double x = m_x[i];
    const double y = m_y[i];
    bool crowded = std::min({x, y, m_room - x, m_room - y}) <= wall_cut;
    if (!crowded) {
      m_grid.ForEachNear(x, y, pair_cut, [&](std::uint32_t j, double jx, double jy) {
        const double dx = jx - x;
        const double dy = jy - y;
        if (j != i && dx * dx + dy * dy <= pair_cut * pair_cut) crowded = true;
      });
    }
    if (crowded) {
      m_active.push_back(i);
      continue;
    }
    b2Body* body = m_bodies[i];
    m_free.push_back(
        {i, body->GetWorldCenter(), body->GetAngle(), body->GetLinearVelocity(), body->GetAngularVelocity()});
    body->SetAwake(false);  // also zeroes its Box2D velocity; the flight keeps the real one
    if (m_controls[i] != nullptr) m_controls[i]->SetAwake(false);
  }
  m_freeRobotRounds += m_free.size();
}

// One substep of every free robot, as Box2D would step it alone with its control body: the
// joint's drive (DriveAlone), then the position integrates the new velocity and the bristles
// remove backward sliding. A free robot Box2D has woken (something touched it after all) is set
// where its flight has got to and stepped from then on.
void RoomPhysics::AdvanceFree(bool no_reverse, std::span<const Command> commands, double dt) {
  const auto h = static_cast<float>(dt);
  std::size_t kept = 0;
  for (FreeFlight& flight : m_free) {
    const b2Body* body = m_bodies[flight.index];
    Motion motion{flight.angle, flight.velocity, flight.spin};
    DriveAlone(motion, commands[flight.index], flight.index, dt);
    flight.velocity = motion.velocity;
    flight.spin = motion.spin;
    flight.centre += h * flight.velocity;
    flight.angle += h * flight.spin;
    if (no_reverse)
      flight.velocity = WithoutBackslide(flight.velocity, {std::cos(flight.angle), std::sin(flight.angle)});
    if (!body->IsAwake()) {
      m_free[kept++] = flight;
      continue;
    }
    Land(flight);
    m_active.insert(std::upper_bound(m_active.begin(), m_active.end(), flight.index), flight.index);
    ++m_adaptiveMisses;
  }
  m_free.resize(kept);
}

// Puts a free robot where its flight has got to, awake and with its velocity, so Box2D steps it
// from there (after a miss, or in the next round).
void RoomPhysics::Land(const FreeFlight& flight) {
  b2Body* body = m_bodies[flight.index];
  body->SetTransform(flight.centre, flight.angle);
  body->SetAwake(true);
  body->SetLinearVelocity(flight.velocity);
  body->SetAngularVelocity(flight.spin);
  if (m_controls[flight.index] != nullptr) m_controls[flight.index]->SetAwake(true);
}

void RoomPhysics::LandFree() {
  for (const FreeFlight& flight : m_free) Land(flight);
  m_free.clear();
}

// Bristles block backward sliding: remove the velocity component against the heading.
// (Undoing backward displacement too was tried and rejected: two robots meeting
// head-on then both refuse to yield and their overlap never resolves.) Within the
// substep of an impact the solver may still move a robot back a little: 0.0006 per
// round at the default hold; below ground_friction 1.5 a pusher can win outright.
void RoomPhysics::Ratchet() {
  for (const std::size_t i : m_active) {
    b2Body* body = m_bodies[i];
    // The body's rotation already holds (cos, sin) of its angle (b2Rot::Set: cosf, sinf).
    const b2Rot& q = body->GetTransform().q;
    body->SetLinearVelocity(WithoutBackslide(body->GetLinearVelocity(), {q.c, q.s}));
  }
}

std::uint64_t RoomPhysics::StateHash() const {
  std::uint64_t hash = 0x6A09E667F3BCC909ULL;
  auto add = [&hash](float value) { hash = Mix64(hash ^ std::bit_cast<std::uint32_t>(value)); };
  for (const b2Body* body : m_bodies) {
    const b2Transform& xf = body->GetTransform();
    add(xf.p.x);
    add(xf.p.y);
    add(body->GetAngle());
    add(body->GetLinearVelocity().x);
    add(body->GetLinearVelocity().y);
    add(body->GetAngularVelocity());
  }
  return hash;
}

}  // namespace bristle::detail

// Box2D 2.4 times every phase of every step, and of every island's solve, with gettimeofday
// for b2World::GetProfile, which Bristle never reads. Every lone robot is an island, so at
// n = 1,000 that is tens of thousands of clock reads a round: 10% of a dense com_rendezvous run
// in perf (vdso and b2Timer). libbox2d calls its timer through the PLT, so these definitions
// take the place of its own in any program linking the engine: the profile reads 0 and nothing
// else changes (the timers feed only the profile; bench_digest identical).
#if defined(__linux__)
b2Timer::b2Timer() { Reset(); }
void b2Timer::Reset() {
  m_start_sec = 0;
  m_start_usec = 0;
}
float b2Timer::GetMilliseconds() const { return 0.0F; }
#endif
