#pragma once
// The radio medium: what robots send in one step reaches the live robots in a later one. Every
// reception (one message to one live receiver) is decided by a loss model (radio.hpp); one that
// is not lost may be held back (delay), copied (duplication) or shuffled in its receiver's inbox
// (reordering), each from its own random stream of the run's seed (docs/radio.md).
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "cobuild/coord/inbox.hpp"
#include "cobuild/coord/message.hpp"
#include "cobuild/coord/random.hpp"
#include "cobuild/sim/neighbour_grid.hpp"
#include "cobuild/sim/radio.hpp"
#include "cobuild/sim/run.hpp"

namespace cobuild::sim {

// How the medium finds the robots within reach of a sender: through the grid, or by testing
// every robot (the brute force the grid is checked and measured against; the same receptions).
enum class ReachSearch : std::uint8_t { grid, every_robot };

// What the medium does to messages that are not lost (RadioParams' last three fields), and who
// hears them at all.
struct MediumImpairments {
  int max_delay = 1;       // steps: each reception arrives 1..max_delay steps after sending
  double duplicate = 0.0;  // probability a reception is delivered a second time, later
  double reorder = 0.0;    // probability a receiver's inbox of one step is shuffled
  // m: robots further than this from the sender (at the delivering step's start) do not hear
  // it; 0: every robot hears every broadcast (radio.range_limited off), as do all robots when
  // their poses are not given.
  double reach = 0.0;
  ReachSearch search = ReachSearch::grid;
};
MediumImpairments impairments_of(const RadioParams& radio);

struct MediumCounters {
  long sent = 0;
  long receptions = 0;  // loss decisions: one message to one live receiver, in its due step
  long delivered = 0;   // copies put in inboxes (on time, late and duplicate)
  long lost = 0;        // loss decisions that lost the message
  long delayed = 0;     // receptions not lost and held back one step or more
  long duplicated = 0;  // extra copies made
  long reordered = 0;   // copies delivered at another position of their inbox than sent
  long expired = 0;     // held copies whose receiver had crashed when they came due
};

class Medium {
 public:
  // `seed` is the run's master seed; the medium draws from Stream::medium's streams.
  Medium(int robots, std::unique_ptr<LossModel> loss, std::uint64_t seed,
         MediumImpairments impairments = {});

  // Messages sent in `step` by live robots (sender must be set); due in step + 1.
  void send(int step, std::span<const coord::Message> messages);
  // The same, taking the messages over instead of copying them: `messages` is left empty (with
  // storage the medium no longer needs, for the caller's next step).
  void send(int step, std::vector<coord::Message>&& messages);
  // The messages of the last send, valid until the next deliver().
  std::span<const coord::Message> last_sent() const {
    return std::span<const coord::Message>(pending_).subspan(last_sent_from_);
  }

  // Step 2: decides everything due in `step` for the robots alive now (a broadcast for every
  // live robot but its sender, a unicast for its live receiver only; with a reach and `poses`,
  // only those within reach) and delivers what is not lost and not held back, then the held
  // copies that come due now.
  void deliver(int step, std::span<const bool> alive, std::span<const coord::Pose2> poses = {});

  // Results of the last deliver(): the messages, one reception per loss decision or late copy,
  // inbox per robot (a view of the messages, valid until the next deliver()).
  std::span<const coord::Message> delivered_messages() const { return due_; }
  std::span<const Reception> receptions() const { return receptions_; }
  coord::Inbox inbox(coord::RobotId robot) const {
    return {due_, inboxes_[static_cast<std::size_t>(robot)]};
  }
  const MediumCounters& totals() const { return totals_; }
  const MediumCounters& last_step() const { return last_; }
  // Copies held for a later step.
  std::size_t held() const { return held_.size(); }

 private:
  struct Held {
    int deliver_step = 0;
    coord::RobotId receiver = coord::kNone;
    coord::Message message;
  };
  void decide(int step, const coord::Message& message, int index, coord::RobotId receiver);
  // Decides `message` (on-time index `index`) for every live robot that hears it, in id order.
  void decide_receivers(int step, const coord::Message& message, int index,
                        std::span<const bool> alive, std::span<const coord::Pose2> poses);
  void deliver_held(int step, std::span<const bool> alive);
  void shuffle_inboxes();

  std::unique_ptr<LossModel> loss_;
  MediumImpairments impairments_;
  coord::Rng rng_;  // loss decisions (MediumStream::loss)
  coord::Rng delay_rng_;
  coord::Rng duplicate_rng_;
  coord::Rng reorder_rng_;
  // Sent and not yet due, in send order, with the step each comes due in.
  std::vector<coord::Message> pending_;
  std::vector<int> pending_steps_;
  std::size_t last_sent_from_ = 0;  // the last send's first message in pending_
  std::vector<Held> held_;          // in the order they were held
  std::vector<coord::Message> due_;
  std::vector<Reception> receptions_;
  // Per robot, the positions in due_ of the messages delivered to it, in delivery order: a
  // broadcast is stored once however many robots hear it.
  std::vector<std::vector<std::uint32_t>> inboxes_;
  std::vector<std::uint32_t> shuffled_;  // reordering: one inbox's new order
  MediumCounters totals_;
  MediumCounters last_;
  NeighbourGrid grid_;                        // range-limited: the robots by cell, this step
  std::vector<coord::RobotId> hearers_;       // range-limited: those within reach of one sender
  coord::RobotId hearers_of_ = coord::kNone;  // the sender hearers_ holds, this step
};

}  // namespace cobuild::sim
