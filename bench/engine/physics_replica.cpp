// SPDX-License-Identifier: MIT
#include "physics_replica.h"

#include <bit>
#include <cmath>
#include <numbers>

#include "bristle/engine/noise.h"

namespace bristle::bench {
namespace {

// world.cpp's scale and wall thickness (room units); the StateHash comparison catches a change there.
constexpr double kMetersPerUnit = 4.0;
constexpr double kWallThickness = 1.0;

b2Vec2 ToBox2d(double x, double y) {
  return {static_cast<float>(x * kMetersPerUnit), static_cast<float>(y * kMetersPerUnit)};
}

}  // namespace

PhysicsReplica::PhysicsReplica(const WorldDef& def, std::span<const Pose> poses) : m_def(def) {
  m_physics.SetAllowSleeping(false);
  const double size = def.room_size;
  const double t = kWallThickness;
  const struct {
    double cx, cy, half_w, half_h;
  } walls[] = {{-t / 2.0, size / 2.0, t / 2.0, size / 2.0 + t},
               {size + t / 2.0, size / 2.0, t / 2.0, size / 2.0 + t},
               {size / 2.0, -t / 2.0, size / 2.0 + t, t / 2.0},
               {size / 2.0, size + t / 2.0, size / 2.0 + t, t / 2.0}};
  for (const auto& wall : walls) {
    b2BodyDef body_def;
    body_def.type = b2_staticBody;
    body_def.position = ToBox2d(wall.cx, wall.cy);
    b2Body* body = m_physics.CreateBody(&body_def);
    b2PolygonShape box;
    box.SetAsBox(static_cast<float>(wall.half_w * kMetersPerUnit), static_cast<float>(wall.half_h * kMetersPerUnit));
    b2FixtureDef fixture;
    fixture.shape = &box;
    fixture.friction = static_cast<float>(def.physics.contact_friction);
    fixture.restitution = 0.0F;
    body->CreateFixture(&fixture);
  }
  const double r = def.robot.diameter / 2.0;
  for (const Pose& pose : poses) {
    b2BodyDef body_def;
    body_def.type = b2_dynamicBody;
    body_def.position = ToBox2d(pose.x, pose.y);
    body_def.angle = static_cast<float>(pose.heading);
    body_def.allowSleep = false;
    b2Body* body = m_physics.CreateBody(&body_def);
    b2CircleShape circle;
    circle.m_radius = static_cast<float>(r * kMetersPerUnit);
    b2FixtureDef fixture;
    fixture.shape = &circle;
    fixture.density = static_cast<float>(1.0 / (std::numbers::pi * circle.m_radius * circle.m_radius));
    fixture.friction = static_cast<float>(def.physics.contact_friction);
    fixture.restitution = 0.0F;
    body->CreateFixture(&fixture);

    b2BodyDef control_def;
    control_def.type = b2_kinematicBody;
    control_def.position = body_def.position;
    control_def.angle = body_def.angle;
    b2Body* control = m_physics.CreateBody(&control_def);

    b2FrictionJointDef joint_def;
    joint_def.bodyA = control;
    joint_def.bodyB = body;
    joint_def.localAnchorA.SetZero();
    joint_def.localAnchorB.SetZero();
    joint_def.collideConnected = false;
    m_joints.push_back(static_cast<b2FrictionJoint*>(m_physics.CreateJoint(&joint_def)));
    m_bodies.push_back(body);
    m_controls.push_back(control);
  }
}

void PhysicsReplica::Round(std::span<const Command> commands) {
  const PhysicsDef& physics_def = m_def.physics;
  const double dt = 1.0 / physics_def.substeps;
  const auto force = static_cast<float>(physics_def.drive_force * kMetersPerUnit);
  const auto torque = static_cast<float>(physics_def.drive_torque * kMetersPerUnit * kMetersPerUnit);
  const auto hold = static_cast<float>(physics_def.ground_friction);
  const std::size_t count = m_bodies.size();
  for (std::size_t i = 0; i < count; ++i) {
    const bool standing = commands[i].speed == 0.0;
    m_joints[i]->SetMaxForce(standing ? force * hold : force);
    m_joints[i]->SetMaxTorque(standing && commands[i].turn == 0.0 ? torque * hold : torque);
    m_controls[i]->SetTransform(m_bodies[i]->GetPosition(), m_bodies[i]->GetAngle());
  }
  for (int step = 0; step < physics_def.substeps; ++step) {
    for (std::size_t i = 0; i < count; ++i) {
      const Command& command = commands[i];
      const double heading = m_bodies[i]->GetAngle() + 0.5 * command.turn * dt;
      const double speed = command.speed * kMetersPerUnit;
      m_controls[i]->SetLinearVelocity(
          {static_cast<float>(speed * std::cos(heading)), static_cast<float>(speed * std::sin(heading))});
      m_controls[i]->SetAngularVelocity(static_cast<float>(command.turn));
    }
    m_physics.Step(static_cast<float>(dt), physics_def.velocity_iterations, physics_def.position_iterations);
    if (!physics_def.no_reverse) continue;
    for (b2Body* body : m_bodies) {
      const float angle = body->GetAngle();
      const b2Vec2 forward(std::cos(angle), std::sin(angle));
      const b2Vec2 v = body->GetLinearVelocity();
      const float along = b2Dot(v, forward);
      if (along < 0.0F) body->SetLinearVelocity(v - along * forward);
    }
  }
}

std::uint64_t PhysicsReplica::StateHash() const {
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

CommandLog RecordCommands(World& world, int rounds) {
  CommandLog log;
  log.reserve(static_cast<std::size_t>(rounds));
  for (int r = 0; r < rounds; ++r) {
    world.Step();
    std::vector<Command>& commands = log.emplace_back();
    commands.reserve(world.Robots().size());
    for (const RobotState& robot : world.Robots()) commands.push_back(robot.command);
  }
  return log;
}

}  // namespace bristle::bench
