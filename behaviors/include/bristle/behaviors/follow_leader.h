// SPDX-License-Identifier: MIT
// `follow_leader`: follow the leader (paper III.B, Fig. 2).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "bristle/api/controller.h"
#include "bristle/api/params.h"
#include "bristle/behaviors/seeker.h"

namespace bristle {

/// The leader's pre-ordained course, expressed in its own start frame (no global position).
struct CourseConfig {
  /// What the course is made of.
  enum class Kind : std::uint8_t {
    Circle,     ///< constant speed and turn radius, counterclockwise
    Waypoints,  ///< a loop through points given in the start frame (x forward, y left), by dead reckoning
    Program,    ///< a loop of command rows [rounds, speed, turn_deg]
  };
  Kind kind = Kind::Circle;               ///< course type
  double speed = 0.05;                    ///< leader speed (room units / round), below full speed
  double radius = 1.5;                    ///< circle turn radius (room units)
  ParamTable waypoints;                   ///< rows [x, y] in the start frame (room units)
  ParamTable program;                     ///< rows [rounds, speed, turn_deg]
  double tolerance = 0.3;                 ///< a waypoint is reached within this dead-reckoned distance (room units)
  double max_turn = 0.17453292519943295;  ///< largest turn per round (radians)
};

/// Drives a course by dead reckoning: the leader integrates its own commands from its start
/// pose (x = 0, y = 0, heading 0), the only frame a distance-only robot has.
class Course {
 public:
  /// A course starting at the start-frame origin.
  explicit Course(CourseConfig config);
  /// The command for this round; advances the dead-reckoned pose by it.
  Command Next();
  /// Dead-reckoned position (start-frame room units) and heading (radians).
  double X() const { return m_x; }
  /// Dead-reckoned y (start-frame room units).
  double Y() const { return m_y; }
  /// Dead-reckoned heading (radians).
  double Heading() const { return m_heading; }
  /// Index of the waypoint (or program row) being driven to.
  std::size_t Leg() const { return m_leg; }

 private:
  CourseConfig m_config;
  double m_x = 0.0;
  double m_y = 0.0;
  double m_heading = 0.0;
  std::size_t m_leg = 0;
  std::int64_t m_legRounds = 0;
};

/// Resolved settings of one follow_leader robot.
struct FollowLeaderConfig {
  Uid leader = 1;               ///< the leader's UID
  double close_distance = 0.6;  ///< directly close: d_iL below this (room units)
  double link_distance = 0.4;   ///< close through robot j: d_ij below this and j close (room units)
  int max_hops = 7;             ///< longest chain of "close" links accepted (n - 1 by default)
  double join_angle = 0.0;      ///< chain joins only chasing within this angle of the leader's back (radians; 0 = any)
  double join_min_closing = 0.0;  ///< ... closing on d_iL at least this fast (room units / round)
  bool track = false;  ///< estimate the leader's relative pose from readings and both robots' motions, and steer by it
  double hold_distance = 0.4;  ///< tracking: a close robot steers to keep this distance to the leader (room units)
  double chain_spacing =
      0.35;  ///< tracking: a robot close through a chain of h links keeps hold_distance + (h - 1) x this (room units)
  double track_heading_sd = 0.35;  ///< tracking: steer by the estimate only while its heading is this certain (radians)
  double track_position_sd = 0.3;  ///< ... and its position this certain (room units)
  double track_range_sigma = 0.1;  ///< tracking: the reading noise the tracker assumes (room units)
  int track_memory_rounds =
      33;  ///< tracking: rounds over which a hypothesis' past readings weigh in its likelihood (rounds)
  double track_turn_gain = 0.3;              ///< tracking: turn per round per radian of heading error
  double track_speed_gain = 0.1;             ///< tracking: extra speed per room unit beyond hold_distance (1 / round)
  std::size_t max_bytes = kMaxPayloadBytes;  ///< radio cap (bytes)
  SeekerConfig seeker;                       ///< the rendezvous search for far followers
  CourseConfig course;                       ///< the leader's course
};

/// The leader drives its course and broadcasts its motion; followers rendezvous while far
/// and copy the leader's motion while close (directly or through a chain of close robots).
class LeaderTracker;
struct LeaderEstimate;

class FollowLeaderController final : public Controller {
 public:
  /// Robot `self` with settings `config`.
  FollowLeaderController(Uid self, const FollowLeaderConfig& config);
  /// Out of line: the tracker's type is private to the library.
  ~FollowLeaderController() override;
  /// 13 bytes: [kind, flags, hop, parent uint16, leader speed float32, leader turn float32].
  std::optional<Message> Communicate(const Perception& perception) override;
  /// Re-evaluates closeness from the inbox, then copies the leader or searches.
  Decision Decide(const Perception& perception) override;
  /// Leader for the leader (red from round 0), else Searching.
  Status InitialStatus() const override { return m_self == m_config.leader ? Status::Leader : Status::Searching; }
  /// "restarts" of the search, "joins" (far -> close), "drops" (close -> far).
  std::vector<std::pair<std::string, std::int64_t>> Counters() const override;
  /// Bytes kept between rounds: the object plus its containers' contents.
  std::optional<std::size_t> StateBytes() const override;
  /// True while this robot considers itself close.
  bool Close() const { return m_hop > 0; }
  /// Links from this robot to the leader (1 = directly close; 0 = far, or the leader itself).
  int Hop() const { return m_hop; }
  /// The far followers' rendezvous search (its phase and last derivative).
  const DerivativeSeeker& Seeker() const { return m_seeker; }
  /// The robot this one relies on for closeness (the leader when directly close; 0 when far).
  Uid Parent() const { return m_parent; }

 private:
  Uid m_self;
  FollowLeaderConfig m_config;
  DerivativeSeeker m_seeker;
  std::unique_ptr<LeaderTracker> m_tracker;  // robust: the leader's pose in this robot's frame (null when off)
  Command m_lastOwn;                         // this robot's own command of last round (the tracker's motion model)
  std::optional<Command> TrackedCommand(bool close, std::optional<double> toLeader);
  std::optional<LeaderEstimate> ConfidentEstimate() const;
  Course m_course;
  int m_hop = 0;
  Uid m_parent = 0;
  Command m_leaderMotion;  // last known leader command (copied while close)
  bool m_haveMotion = false;
  Command m_sent;  // the leader's own command of last round (what it broadcasts)
  std::int64_t m_joins = 0;
  std::int64_t m_drops = 0;
};

/// Parameters of `follow_leader`.
std::vector<ParamSpec> FollowLeaderParams();

/// Settings for one robot from resolved `params` and the robot's `context` (throws ParamError on a bad course).
FollowLeaderConfig MakeFollowLeaderConfig(const ControllerContext& context, const Params& params);

}  // namespace bristle
