// SPDX-License-Identifier: MIT
// Radio: one message per robot per round, delivered before the same round's decide
// phase, in sender order, error-free, optionally within a range; bytes are counted.
#include <gtest/gtest.h>

#include "bristle/api/forwarding_perception.h"
#include "bristle/api/static_perception.h"
#include "bristle/engine/world.h"
#include "test_support.h"

namespace bristle {
namespace {

// Broadcasts (own UID, round) with `bytes` bytes, and records the inbox it sees.
class Chatter final : public Controller {
 public:
  Chatter(std::vector<std::vector<std::pair<Uid, std::int64_t>>>& heard, std::uint8_t bytes)
      : m_heard(heard), m_bytes(bytes) {}
  std::optional<Message> Communicate(const Perception& p) override {
    EXPECT_EQ(p.InboxSize(), 0U) << "no inbox before delivery";
    EXPECT_TRUE(p.Inbox().empty()) << "no inbox view before delivery";
    if (m_bytes == 0) return std::nullopt;
    Message message;
    message.Append(static_cast<std::uint32_t>(p.Self()));
    message.Append(static_cast<std::int32_t>(p.Round()));
    message.size = m_bytes;
    return message;
  }
  Decision Decide(const Perception& p) override {
    auto& heard = m_heard[p.Self() - 1];
    // The view is the same messages in the same order, whichever layout the engine used
    // (everyone hears everyone with or without an own message to leave out, or a range's lists).
    const InboxView view = p.Inbox();
    EXPECT_EQ(view.size(), p.InboxSize());
    for (std::size_t i = 0; i < view.size() && i < p.InboxSize(); ++i) EXPECT_EQ(&view[i], &p.InboxAt(i)) << i;
    for (std::size_t i = 0; i < p.InboxSize(); ++i) {
      const Message& m = p.InboxAt(i);
      EXPECT_EQ(*m.Read<std::uint32_t>(0), m.sender) << "sender is filled in by the engine";
      heard.emplace_back(m.sender, *m.Read<std::int32_t>(4));
    }
    return {};
  }

 private:
  std::vector<std::vector<std::pair<Uid, std::int64_t>>>& m_heard;
  std::uint8_t m_bytes;
};

TEST(Radio, SameRoundDeliveryInSenderOrderWithoutOwnMessage) {
  const WorldDef def;
  const auto poses = RandomPlacement(def, 5, 1);
  std::vector<std::vector<std::pair<Uid, std::int64_t>>> heard(5);
  // Robot 3 stays silent.
  World world(def, poses, [&](const ControllerContext& c) -> std::unique_ptr<Controller> {
    return std::make_unique<Chatter>(heard, c.uid == 3 ? 0 : 8);
  });
  world.Step();
  world.Step();
  const std::vector<std::pair<Uid, std::int64_t>> for_robot_1{{2, 1}, {4, 1}, {5, 1}, {2, 2}, {4, 2}, {5, 2}};
  EXPECT_EQ(heard[0], for_robot_1);
  const std::vector<std::pair<Uid, std::int64_t>> for_robot_3{{1, 1}, {2, 1}, {4, 1}, {5, 1},
                                                              {1, 2}, {2, 2}, {4, 2}, {5, 2}};
  EXPECT_EQ(heard[2], for_robot_3);
  EXPECT_EQ(world.BytesSentBy(1), 16U);
  EXPECT_EQ(world.BytesSentBy(3), 0U);
  EXPECT_EQ(world.BytesSent(), 4U * 16U);
  EXPECT_EQ(world.LastMessages().size(), 4U);
  EXPECT_EQ(world.Robots()[0].message_bytes, 8);
  EXPECT_EQ(world.Robots()[2].message_bytes, 0);
}

Message From(Uid sender) {
  Message message;
  message.sender = sender;
  message.Append(static_cast<std::uint32_t>(sender));
  return message;
}

// A perception that hears only the first of its inner inbox's messages, overriding InboxAt alone.
class FirstOnly final : public ForwardingPerception {
 public:
  using ForwardingPerception::ForwardingPerception;
  std::size_t InboxSize() const override { return std::min<std::size_t>(Inner().InboxSize(), 1); }
  const Message& InboxAt(std::size_t i) const override { return Inner().InboxAt(i); }
};

TEST(Radio, InboxViewOfHandMadeAndWrappedPerceptions) {
  StaticPerception senses;
  senses.inbox = {From(2), From(5), From(7)};
  const InboxView view = senses.Inbox();
  ASSERT_EQ(view.size(), 3U);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(&view[i], &senses.inbox[i]);
  // A perception that only overrides InboxSize / InboxAt gets a view through them, so a
  // wrapper that changes the inbox is seen changed by behaviors that read the view.
  const FirstOnly wrapped(senses);
  const InboxView narrowed = wrapped.Inbox();
  ASSERT_EQ(narrowed.size(), 1U);
  EXPECT_EQ(narrowed[0].sender, 2U);
  EXPECT_TRUE(InboxView().empty());
}

TEST(Radio, RangeLimitsDelivery) {
  WorldDef def;
  def.radio.range = 1.5;
  const std::vector<Pose> poses{{1.0, 1.0, 0.0}, {2.0, 1.0, 0.0}, {3.4, 1.0, 0.0}, {8.0, 8.0, 0.0}};
  std::vector<std::vector<std::pair<Uid, std::int64_t>>> heard(4);
  World world(def, poses, [&](const ControllerContext&) -> std::unique_ptr<Controller> {
    return std::make_unique<Chatter>(heard, 8);
  });
  world.Step();
  EXPECT_EQ(heard[0], (std::vector<std::pair<Uid, std::int64_t>>{{2, 1}}));
  EXPECT_EQ(heard[1], (std::vector<std::pair<Uid, std::int64_t>>{{1, 1}, {3, 1}}));
  EXPECT_EQ(heard[2], (std::vector<std::pair<Uid, std::int64_t>>{{2, 1}}));
  EXPECT_TRUE(heard[3].empty());
}

TEST(Radio, OversizedMessageIsRefusedWithTheRobotNamed) {
  WorldDef def;
  def.radio.max_bytes = 4;
  const std::vector<Pose> poses{{1.0, 1.0, 0.0}, {3.0, 3.0, 0.0}};
  std::vector<std::vector<std::pair<Uid, std::int64_t>>> heard(2);
  World world(def, poses, [&](const ControllerContext& c) -> std::unique_ptr<Controller> {
    EXPECT_EQ(c.max_message_bytes, 4U) << "controllers are told the cap";
    return std::make_unique<Chatter>(heard, c.uid == 2 ? 8 : 4);
  });
  try {
    world.Step();
    FAIL() << "an 8-byte message over a 4-byte cap must be refused";
  } catch (const ControllerError& error) {
    EXPECT_EQ(error.Robot(), 2U);
    EXPECT_NE(std::string(error.what()).find("radio.max_bytes"), std::string::npos);
  }
}

// GCC 12 with -fsanitize=address,undefined (the asan preset) inlines Read<double>(60) and warns
// -Warray-bounds about the memcpy on the path its size check has already excluded.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Warray-bounds"
#endif
TEST(Radio, PayloadHelpersRefuseToOverflow) {
  Message message;
  for (std::size_t i = 0; i < kMaxPayloadBytes / 8; ++i) EXPECT_TRUE(message.Append(static_cast<double>(i)));
  EXPECT_FALSE(message.Append(std::uint8_t{1}));
  EXPECT_EQ(message.size, kMaxPayloadBytes);
  EXPECT_EQ(*message.Read<double>(8), 1.0);
  EXPECT_FALSE(message.Read<double>(kMaxPayloadBytes - 4).has_value());
}
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

}  // namespace
}  // namespace bristle
