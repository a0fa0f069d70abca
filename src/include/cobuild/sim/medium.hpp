#pragma once
// The radio medium: what robots send in one step reaches the live robots in a later one. Every
// reception (one message to one live receiver) is decided by a loss model; the default loses each
// independently with a fixed probability, others (bursts, range, delay) plug in as LossModel or
// by giving a message a later delivery step.
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "cobuild/coord/message.hpp"
#include "cobuild/coord/random.hpp"
#include "cobuild/sim/run.hpp"

namespace cobuild::sim {

class LossModel {
 public:
  virtual ~LossModel() = default;
  // Called once per delivery phase with every robot's pose (id order; empty when unknown), so
  // range- or obstacle-based models can decide per receiver.
  virtual void begin_step(int /*step*/, std::span<const coord::Pose2> /*poses*/) {}
  // Steps after sending at which `message` is delivered (>= 1): delay models override it.
  virtual int delivery_delay(const coord::Message& /*message*/, coord::Rng& /*rng*/) { return 1; }
  // Whether `receiver` loses `message` in `step`; `rng` is the medium's own stream.
  virtual bool lose(const coord::Message& message, coord::RobotId receiver, int step,
                    coord::Rng& rng) = 0;
};

// Each receiver loses each message independently with probability `loss`.
class IndependentLoss final : public LossModel {
 public:
  explicit IndependentLoss(double loss) : loss_(loss) {}
  bool lose(const coord::Message&, coord::RobotId, int, coord::Rng& rng) override {
    return rng.chance(loss_);
  }

 private:
  double loss_;
};

struct MediumCounters {
  long sent = 0;
  long receptions = 0;  // delivery attempts to live receivers
  long delivered = 0;
  long lost = 0;
};

class Medium {
 public:
  // `seed` is the run's master seed; the medium draws from Stream::medium.
  Medium(int robots, std::unique_ptr<LossModel> loss, std::uint64_t seed);

  // Messages sent in `step` by live robots (sender must be set); delivered in step + 1 (or the
  // loss model's delay).
  void send(int step, std::span<const coord::Message> messages);

  // Step 2: delivers everything due in `step` to the robots alive now. A broadcast goes to every
  // live robot but its sender, a unicast to its live receiver only.
  void deliver(int step, std::span<const bool> alive, std::span<const coord::Pose2> poses = {});

  // Results of the last deliver(): the messages, one reception per attempt, inbox per robot.
  std::span<const coord::Message> delivered_messages() const { return due_; }
  std::span<const Reception> receptions() const { return receptions_; }
  std::span<const coord::Message> inbox(coord::RobotId robot) const { return inboxes_[robot]; }
  const MediumCounters& totals() const { return totals_; }
  const MediumCounters& last_step() const { return last_; }

 private:
  struct Pending {
    int deliver_step = 0;
    coord::Message message;
  };
  std::unique_ptr<LossModel> loss_;
  coord::Rng rng_;
  std::vector<Pending> pending_;
  std::vector<coord::Message> due_;
  std::vector<Reception> receptions_;
  std::vector<std::vector<coord::Message>> inboxes_;
  MediumCounters totals_;
  MediumCounters last_;
};

}  // namespace cobuild::sim
