#include "cobuild/sim/medium.hpp"

#include <algorithm>
#include <utility>

namespace cobuild::sim {

Medium::Medium(int robots, std::unique_ptr<LossModel> loss, std::uint64_t seed)
    : loss_(std::move(loss)),
      rng_(coord::derive_seed(seed, coord::Stream::medium)),
      inboxes_(static_cast<std::size_t>(robots)) {}

void Medium::send(int step, std::span<const coord::Message> messages) {
  for (const coord::Message& message : messages) {
    pending_.push_back({step + std::max(1, loss_->delivery_delay(message, rng_)), message});
  }
  totals_.sent += static_cast<long>(messages.size());
}

void Medium::deliver(int step, std::span<const bool> alive, std::span<const coord::Pose2> poses) {
  loss_->begin_step(step, poses);
  due_.clear();
  receptions_.clear();
  for (auto& inbox : inboxes_)
    inbox.clear();
  last_ = {};
  // Pending stays in send order; the due ones leave it in that order.
  std::size_t kept = 0;
  for (std::size_t i = 0; i < pending_.size(); ++i) {
    if (pending_[i].deliver_step <= step) {
      due_.push_back(std::move(pending_[i].message));
    } else {
      pending_[kept++] = std::move(pending_[i]);
    }
  }
  pending_.resize(kept);
  const int robots = static_cast<int>(inboxes_.size());
  for (std::size_t index = 0; index < due_.size(); ++index) {
    const coord::Message& message = due_[index];
    const bool unicast = message.receiver != coord::kBroadcast;
    for (coord::RobotId receiver = 0; receiver < robots; ++receiver) {
      if (receiver == message.sender || !alive[receiver]) continue;
      if (unicast && receiver != message.receiver) continue;
      const bool lost = loss_->lose(message, receiver, step, rng_);
      receptions_.push_back({static_cast<int>(index), receiver, !lost});
      ++last_.receptions;
      if (lost) {
        ++last_.lost;
      } else {
        ++last_.delivered;
        inboxes_[receiver].push_back(message);
      }
    }
  }
  totals_.receptions += last_.receptions;
  totals_.delivered += last_.delivered;
  totals_.lost += last_.lost;
}

}  // namespace cobuild::sim
