#pragma once
// Where the time of a run's steps goes, for the scaling benchmark (bench/scaling_bench.cpp): the
// run loop adds the medium's, the agents' and the body reports' time, the backend's act() its
// sensors', controllers' and physics'. Only when a profile is given (RunConfig::profile,
// WorldBackend::set_profile): without one no clock is read. It never changes what a run does.
#include <chrono>

namespace cobuild::physics {

struct StepProfile {
  double medium = 0.0;      // s, radio: delivering (loss decisions, inboxes) and sending
  double agents = 0.0;      // s, coord's agent_step for every live robot
  double sensing = 0.0;     // s, body reports (sense) and sensors fired inside act (sonar, camera)
  double behaviours = 0.0;  // s, task controllers: starting tasks, wheel commands per sub-step
  double physics = 0.0;     // s, the world's motion: Box2D steps (kinematic: its motion model)
  double total = 0.0;       // s, whole steps (the rest: faults, hashing, snapshots, invariants)
  long steps = 0;

  StepProfile& operator+=(const StepProfile& other) {
    medium += other.medium;
    agents += other.agents;
    sensing += other.sensing;
    behaviours += other.behaviours;
    physics += other.physics;
    total += other.total;
    steps += other.steps;
    return *this;
  }
};

// Adds the wall time between its construction and its destruction to one part of a profile;
// does nothing, and reads no clock, when the profile is null.
class ProfileTimer {
 public:
  ProfileTimer(StepProfile* profile, double StepProfile::*part)
      : total_(profile != nullptr ? &(profile->*part) : nullptr) {
    if (total_ != nullptr) start_ = Clock::now();
  }
  ~ProfileTimer() {
    if (total_ != nullptr) *total_ += std::chrono::duration<double>(Clock::now() - start_).count();
  }
  ProfileTimer(const ProfileTimer&) = delete;
  ProfileTimer& operator=(const ProfileTimer&) = delete;

 private:
  using Clock = std::chrono::steady_clock;
  double* total_;
  Clock::time_point start_;
};

}  // namespace cobuild::physics
