// SPDX-License-Identifier: MIT
// World's Box2D contact listener: every robot-robot and robot-wall contact as a ContactEvent
// (begin, end, peak impulse, point and approach speed) and the touched-this-round marks.
#include <algorithm>

#include "world_impl.h"

namespace bristle {

using detail::kMetersPerUnit;
using detail::kWallTag;

namespace {

// The key of a contact among its lower robot's open contacts: the other robot, or the wall.
std::uintptr_t PartnerOf(const ContactEvent& event) {
  return event.kind == ContactKind::Robot ? event.b : (kWallTag | static_cast<std::uintptr_t>(event.wall));
}

}  // namespace

bool World::Impl::Classify(std::uintptr_t tag_a, std::uintptr_t tag_b, ContactEvent& event) {
  const bool wall_a = (tag_a & kWallTag) != 0;
  const bool wall_b = (tag_b & kWallTag) != 0;
  if (wall_a && wall_b) return false;
  if (wall_a || wall_b) {
    event.kind = ContactKind::Wall;
    event.a = static_cast<Uid>(wall_a ? tag_b : tag_a);
    event.b = 0;
    event.wall = static_cast<WallSide>((wall_a ? tag_a : tag_b) & ~kWallTag);
    return true;
  }
  event.kind = ContactKind::Robot;
  event.a = static_cast<Uid>(std::min(tag_a, tag_b));
  event.b = static_cast<Uid>(std::max(tag_a, tag_b));
  return true;
}

void World::Impl::BeginContact(b2Contact* contact) {
  ContactEvent event;
  if (!Classify(contact->GetFixtureA()->GetUserData().pointer, contact->GetFixtureB()->GetUserData().pointer, event)) {
    return;
  }
  event.begin_round = round;
  // The manifold is fresh when Box2D reports a beginning contact: its point lies midway between the
  // two surfaces, its normal points from body A to body B. Velocities are those the bodies bring in.
  b2WorldManifold manifold;
  contact->GetWorldManifold(&manifold);
  const b2Vec2 point = manifold.points[0];
  event.x = point.x / kMetersPerUnit;
  event.y = point.y / kMetersPerUnit;
  const b2Vec2 closing =
      contact->GetFixtureA()->GetBody()->GetLinearVelocity() - contact->GetFixtureB()->GetBody()->GetLinearVelocity();
  event.approach_speed = b2Dot(closing, manifold.normal) / kMetersPerUnit;
  Touched(event);
  const std::size_t index = contacts.Begin(event);
  open_contacts[event.a - 1].push_back({PartnerOf(event), index, 0.0});
}

void World::Impl::EndContact(b2Contact* contact) {
  ContactEvent event;
  if (!Classify(contact->GetFixtureA()->GetUserData().pointer, contact->GetFixtureB()->GetUserData().pointer, event)) {
    return;
  }
  OpenContact* open = FindOpen(event);
  if (open == nullptr) return;
  contacts.End(open->event, round);
  Touched(contacts.Events()[open->event]);
  std::vector<OpenContact>& list = open_contacts[event.a - 1];
  *open = list.back();
  list.pop_back();
}

// Marks the robots of `event` as touched this round (a contact that begins and ends within one round counts).
void World::Impl::Touched(const ContactEvent& event) {
  if (event.a >= 1 && event.a <= count) last_touch[event.a - 1] = round;
  if (event.kind == ContactKind::Robot && event.b >= 1 && event.b <= count) last_touch[event.b - 1] = round;
}

void World::Impl::PostSolve(b2Contact* contact, const b2ContactImpulse* impulse) {
  ContactEvent event;
  if (!Classify(contact->GetFixtureA()->GetUserData().pointer, contact->GetFixtureB()->GetUserData().pointer, event)) {
    return;
  }
  OpenContact* open = FindOpen(event);
  if (open == nullptr) return;
  float total = 0.0F;
  for (int k = 0; k < impulse->count; ++k) total += impulse->normalImpulses[k];
  const double value = total / kMetersPerUnit;  // mass 1, round = 1 s: impulse in room units / round
  // The log keeps the maximum, so only a new peak needs writing (ContactLog::Impulse takes the max too).
  if (value > open->peak) {
    open->peak = value;
    contacts.Impulse(open->event, value);
  }
}

World::Impl::OpenContact* World::Impl::FindOpen(const ContactEvent& event) {
  if (event.a < 1 || event.a > count) return nullptr;
  const std::uintptr_t partner = PartnerOf(event);
  for (OpenContact& open : open_contacts[event.a - 1]) {
    if (open.partner == partner) return &open;
  }
  return nullptr;
}

}  // namespace bristle
