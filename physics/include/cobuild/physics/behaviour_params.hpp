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

// The route a block is pushed along where no straight legs reach its slot and no straight run
// reaches its lane (through a door, round a pillar): planned on the map grown by the block's
// size, as axis-aligned legs (a pushed box goes where its face points; each turn is a re-grip),
// keeping `clearance` more from walls where there is room, so that the block passes a door in
// its middle and a pusher can pass between the block and a wall to re-grip at a turn.
struct BlockRouteParams {
  double clearance = 0.6;          // m beyond the block's own margin (0: none)
  double clearance_weight = 10.0;  // extra cost of a metre pushed with no clearance, per metre
  double turn_cost = 2.0;          // m-equivalent of a turn; 0: the shortest way, not legs
  double retry_period = 2.0;       // s between tries to plan a route when there was none (0: never)
};

// A pusher easing off as its block nears a corner of its route (control/push_pace.hpp).
struct PushPaceParams {
  double corner_floor = 0.1;  // m/s, the block at a corner of its route
  double corner_gain = 0.0;   // 1/s, more per metre from it (0: no easing off; 0.5 tried)
};

// What a robot remembers of what its camera saw.
struct PerceptionParams {
  double block_memory = 30.0;  // s a block seen stays in the robot's memory (out of view since)
  // Camera sightings of a robot within this of where it was seen standing are averaged into one
  // place (the camera's range noise averages out); one farther off starts a new place.
  double body_merge = 0.15;  // m
};

struct BehaviourParams {
  DriveParams drive;
  NavigationParams navigation;
  KeepClearParams keep_clear;
  FormationParams formation;
  BlockRouteParams block_route;
  PushPaceParams push_pace;
  PerceptionParams perception;
};

}  // namespace cobuild::physics
