// SPDX-License-Identifier: MIT
// World's Box2D contact listener: every robot-robot and robot-wall contact as a ContactEvent
// (begin, end, peak impulse, point and approach speed) and the touched-this-round marks.
#include <algorithm>

#include "world_impl.h"

namespace bristle {

using detail::kMetersPerUnit;
using detail::kWallTag;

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
  open_contacts[contact] = contacts.Begin(event);
}

void World::Impl::EndContact(b2Contact* contact) {
  const auto it = open_contacts.find(contact);
  if (it == open_contacts.end()) return;
  contacts.End(it->second, round);
  Touched(contacts.Events()[it->second]);
  open_contacts.erase(it);
}

// Marks the robots of `event` as touched this round (a contact that begins and ends within one round counts).
void World::Impl::Touched(const ContactEvent& event) {
  if (event.a >= 1 && event.a <= count) last_touch[event.a - 1] = round;
  if (event.kind == ContactKind::Robot && event.b >= 1 && event.b <= count) last_touch[event.b - 1] = round;
}

void World::Impl::PostSolve(b2Contact* contact, const b2ContactImpulse* impulse) {
  const auto it = open_contacts.find(contact);
  if (it == open_contacts.end()) return;
  float total = 0.0F;
  for (int k = 0; k < impulse->count; ++k) total += impulse->normalImpulses[k];
  contacts.Impulse(it->second, total / kMetersPerUnit);  // mass 1, round = 1 s: impulse in room units / round
}

}  // namespace bristle
