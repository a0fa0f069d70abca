#pragma once
// The phases of a push at one robot (push_phases.cpp), which step_push (push_behaviour.cpp)
// dispatches on: each takes the pusher one step on in its phase and may move it to another.
#include "box2d/behaviour_internal.hpp"

namespace cobuild::physics::box2d {

// Where this pusher stands against its lane and the block, this step.
struct PusherPose {
  Vec2 p;                     // m
  bool off_lane = false;      // slid off its lane, or onto the block's corner
  double behind = 0.0;        // m along the push direction from the block's centre (< 0 behind)
  double push_heading = 0.0;  // rad
};

DriveCommand back_off(const RobotRuntime& robot);

// approach: to its waiting pose.
DriveCommand step_approach(BehaviourContext& ctx, RobotRuntime& robot, const PushGeometry& g);
// align: at its waiting pose, turns to the push direction.
DriveCommand step_align(const BehaviourContext& ctx, RobotRuntime& robot, const PushGeometry& g,
                        const PusherPose& pose);
// ready and hold: waits at the block for the synchronisation and its partners, then pushes.
DriveCommand step_waiting(const BehaviourContext& ctx, RobotRuntime& robot, const coord::Task& task,
                          const PushGeometry& g, const PusherPose& pose);
// paused: stopped against the block, pushes again once it may.
DriveCommand step_paused(const BehaviourContext& ctx, RobotRuntime& robot, const coord::Task& task,
                         const PushGeometry& g, const PusherPose& pose);
// push: drives the block along its lane until it stalls, slips off or reaches the slot.
DriveCommand step_pushing(BehaviourContext& ctx, RobotRuntime& robot, const coord::Task& task,
                          const PushPlan& plan, const PushGeometry& g, const PusherPose& pose);
// settle: lets the block come to rest in its slot.
DriveCommand step_settle(const BehaviourContext& ctx, RobotRuntime& robot);
// back_off: backs away from the block for a while, then approaches again.
DriveCommand step_back_off(const BehaviourContext& ctx, RobotRuntime& robot);

}  // namespace cobuild::physics::box2d
