#pragma once
// Tuning of the box2d robots' controllers, with defaults; a scene sets any of them in
// [box2d.behaviour] (see docs/behaviour.md). Speeds are fractions of the robot kind's top speed.

namespace cobuild::physics {

struct DriveParams {
  double heading_gain = 3.0;  // 1/s, yaw rate asked per radian of heading error
  double travel_speed = 0.9;  // of max_wheel_speed, cruising between waypoints
};

struct NavigationParams {
  double waypoint_reach = 0.3;      // m, a waypoint this close is passed
  double avoid_range = 0.55;        // m, a forward sonar echo closer than this bends the path
  double avoid_near_goal = 1.0;     // m from the goal inside which echoes no longer bend it
  double front_sonar_period = 0.2;  // s between firings of the forward transducers
  double jam_time = 3.0;            // s without jam_progress of progress: a jam
  double jam_progress = 0.15;       // m closer to the goal that counts as progress
  double backoff_time = 1.0;        // s reversing out of a jam
  double backoff_speed = 0.5;       // of max_wheel_speed, reversing
  double backoff_turn = 1.5;        // rad/s, the largest random turn while reversing
  double replan_goal_moved = 0.4;   // m the goal moves before the path is planned anew
};

struct KeepClearParams {
  double range = 0.6;          // m, an idle robot backs away from echoes closer than this
  double sonar_period = 0.5;   // s between firings of the whole ring while idle
  double site_keep_out = 1.0;  // m around a site that idle robots leave
  double speed = 0.5;          // of max_wheel_speed, backing away
  double least_push = 0.05;    // weight of echoes below which it stands still
};

// How a coalition stands behind the face it pushes (control/formation.hpp).
struct FormationParams {
  double lane_gap = 0.06;  // m between the bodies of pushers side by side
  double row_gap = 0.02;   // m between a pusher in a row behind and the two it pushes
  // m-equivalent a block route adds for each leg pushed in staggered rows (a face too narrow for
  // the coalition side by side): such legs are taken only when no route does without them
  double staggered_leg_cost = 6.0;
};

struct BehaviourParams {
  DriveParams drive;
  NavigationParams navigation;
  KeepClearParams keep_clear;
  FormationParams formation;
};

}  // namespace cobuild::physics
