#include "navigator.hpp"

#include <algorithm>
#include <cmath>

namespace cobuild::physics::box2d::control {
namespace {

constexpr double kApproachGain = 0.8;    // 1/s, speed per metre left near the goal
constexpr double kApproachFloor = 0.08;  // m/s, the least speed towards a goal not yet reached

double dist(Vec2 a, Vec2 b) {
  return std::hypot(a.x - b.x, a.y - b.y);
}

void plan(Navigation& nav, NavigationSelf& self, ControlPort& port, double time, Vec2 goal,
          double to_goal, const std::vector<Vec2>& standing) {
  const Vec2 p{self.pose.x, self.pose.y};
  auto path = port.plan_path(p, goal, nav.jams > 0, standing);
  // Hemmed in by robots (a coalition waiting around it): the way out through them, since they
  // give way, beats a straight line through a block.
  if (!path && (nav.jams > 0 || !standing.empty())) path = port.plan_path(p, goal, false, {});
  nav.active = true;
  nav.standing = standing;
  nav.goal = goal;
  nav.path = path ? *path : std::vector<Vec2>{p, goal};
  nav.next = 1;
  nav.best_distance = to_goal;
  nav.best_time = time;
}

}  // namespace

bool navigate(Navigation& nav, NavigationSelf& self, ControlPort& port,
              const BehaviourParams& params, double time, Vec2 goal, double tolerance,
              const std::vector<Vec2>& standing, DriveCommand& out) {
  const NavigationParams& np = params.navigation;
  const Vec2 p{self.pose.x, self.pose.y};
  const double to_goal = dist(p, goal);
  if (to_goal <= tolerance) {
    out = DriveCommand{};
    return true;
  }
  if (nav.backoff_until > time) {
    out = DriveCommand{-np.backoff_speed * self.kind.max_wheel_speed, nav.backoff_turn};
    return false;
  }
  const bool replan_after_jam = nav.active && nav.path.empty();
  if (!nav.active || dist(nav.goal, goal) > np.replan_goal_moved || replan_after_jam ||
      standing_changed(nav.standing, standing, np.replan_goal_moved)) {
    plan(nav, self, port, time, goal, to_goal, standing);
  }
  while (nav.next + 1 < nav.path.size() && dist(p, nav.path[nav.next]) < np.waypoint_reach) {
    ++nav.next;
  }
  const Vec2 carrot = nav.next < nav.path.size() ? nav.path[nav.next] : goal;
  const double speed = std::min(params.drive.travel_speed * self.kind.max_wheel_speed,
                                kApproachGain * to_goal + kApproachFloor);
  out = steer_to(self.pose, self.kind, carrot, speed, params.drive);
  if (to_goal > np.avoid_near_goal) {
    if (time >= self.next_sonar) {
      self.next_sonar = time + np.front_sonar_period;
      self.sonar = port.fire_front_sonar();
    }
    bend_from_echoes(self.sonar, self.kind, np, out);
  }
  if (to_goal < nav.best_distance - np.jam_progress) {
    nav.best_distance = to_goal;
    nav.best_time = time;
  } else if (time - nav.best_time > np.jam_time) {
    // Jammed (another robot, an unseen block): back off with a random turn, then replan.
    ++nav.jams;
    nav.backoff_until = time + np.backoff_time;
    nav.backoff_turn = self.rng.uniform(-np.backoff_turn, np.backoff_turn);
    nav.path.clear();
    nav.best_distance = to_goal;
    nav.best_time = time + np.backoff_time;
  }
  return false;
}

bool standing_changed(const std::vector<Vec2>& then, const std::vector<Vec2>& now, double moved) {
  if (then.size() != now.size()) return true;
  for (const Vec2 a : now) {
    const bool was_there =
        std::any_of(then.begin(), then.end(), [&](Vec2 b) { return dist(a, b) <= moved; });
    if (!was_there) return true;
  }
  return false;
}

void reset_navigation(Navigation& nav) {
  const int jams = nav.jams;
  nav = Navigation{};
  nav.jams = std::min(jams, 1);
}

}  // namespace cobuild::physics::box2d::control
