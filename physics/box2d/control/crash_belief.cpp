#include "crash_belief.hpp"

#include <algorithm>
#include <cmath>

namespace cobuild::physics::box2d::control {

namespace {

constexpr int kTouchWeight = 10;  // camera sightings a touch of the bumper is worth

double distance(Vec2 a, Vec2 b) {
  return std::hypot(a.x - b.x, a.y - b.y);
}

}  // namespace

WatchedRobot& CrashBelief::watched(coord::RobotId id) {
  if (static_cast<std::size_t>(id) >= robots_.size())
    robots_.resize(static_cast<std::size_t>(id) + 1);
  return robots_[static_cast<std::size_t>(id)];
}

const WatchedRobot* CrashBelief::find(coord::RobotId id) const {
  if (id < 0 || static_cast<std::size_t>(id) >= robots_.size()) return nullptr;
  return &robots_[static_cast<std::size_t>(id)];
}

void CrashBelief::list(coord::RobotId id) {
  const WatchedRobot& r = watched(id);
  const auto at = std::lower_bound(crashed_ids_.begin(), crashed_ids_.end(), id);
  const bool listed = at != crashed_ids_.end() && *at == id;
  const bool wanted = r.crashed && !r.lost;
  if (wanted && !listed) crashed_ids_.insert(at, id);
  if (!wanted && listed) crashed_ids_.erase(at);
}

void CrashBelief::set_crashed(coord::RobotId id, bool crashed, double time) {
  WatchedRobot& r = watched(id);
  if (r.crashed == crashed) return;
  r.crashed = crashed;
  r.crashed_since = time;
  r.lost = false;
  list(id);
}

void CrashBelief::set_lost(coord::RobotId id, bool lost) {
  WatchedRobot& r = watched(id);
  if (r.lost == lost) return;
  r.lost = lost;
  list(id);
}

void CrashBelief::hear(const coord::Command& command, double time) {
  // Heard again (a message since the last command): alive, whatever was believed.
  for (std::size_t i = 0; i < command.heard_ago.size(); ++i) {
    const int ago = command.heard_ago[i];
    WatchedRobot& r = watched(static_cast<coord::RobotId>(i));
    const bool heard = ago >= 0 && (r.heard_ago < 0 || ago < r.heard_ago);
    r.heard_ago = ago;
    if (heard) set_crashed(static_cast<coord::RobotId>(i), false, time);
  }
  // Silent while it executed: crashed, where its last heartbeat put it (a body it senses after
  // that is where it senses it).
  for (const coord::SilentRobot& s : command.silent) {
    WatchedRobot& r = watched(s.robot);
    if (!r.crashed) r.heartbeat_at = Vec2{s.pose.x, s.pose.y};
    set_crashed(s.robot, true, time);
  }
}

void CrashBelief::see(coord::RobotId id, Vec2 at, double time, const PerceptionParams& params) {
  WatchedRobot& r = watched(id);
  if (!r.seen || distance(at, r.still_at) > params.body_merge) {
    r.still_at = at;
    r.still_sightings = 0;
  }
  ++r.still_sightings;
  const double w = 1.0 / r.still_sightings;
  r.still_at =
      Vec2{r.still_at.x + w * (at.x - r.still_at.x), r.still_at.y + w * (at.y - r.still_at.y)};
  r.seen = true;
  r.seen_at = r.still_at;
  r.seen_time = time;
  set_lost(id, false);
}

void CrashBelief::touch(coord::RobotId id, Vec2 at, double time) {
  WatchedRobot& r = watched(id);
  r.still_at = at;
  r.still_sightings = kTouchWeight;
  r.seen = true;
  r.seen_at = at;
  r.seen_time = time;
  set_lost(id, false);
}

void CrashBelief::lost(coord::RobotId id) {
  if (crashed(id)) set_lost(id, true);
}

bool CrashBelief::crashed(coord::RobotId id) const {
  const WatchedRobot* r = find(id);
  return r != nullptr && r->crashed;
}

bool CrashBelief::located(coord::RobotId id) const {
  const WatchedRobot* r = find(id);
  return r != nullptr && r->crashed && !r->lost;
}

bool CrashBelief::seen_since(coord::RobotId id, double time) const {
  const WatchedRobot* r = find(id);
  return r != nullptr && r->seen && r->seen_time >= time - 1e-9;
}

Vec2 CrashBelief::where(coord::RobotId id) const {
  const WatchedRobot* r = find(id);
  if (r == nullptr) return Vec2{};
  // Sensed since it fell silent: that is where the body is now (it may have been shoved).
  const bool sensed_since = r->seen && r->seen_time >= r->crashed_since - 1e-9;
  return sensed_since || !r->crashed ? r->seen_at : r->heartbeat_at;
}

}  // namespace cobuild::physics::box2d::control
