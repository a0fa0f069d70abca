#include "cobuild/sim/medium.hpp"

#include <algorithm>
#include <iterator>
#include <numeric>
#include <utility>

namespace cobuild::sim {

MediumImpairments impairments_of(const RadioParams& radio) {
  MediumImpairments impairments;
  impairments.max_delay = radio.max_delay;
  impairments.duplicate = radio.duplicate;
  impairments.reorder = radio.reorder;
  impairments.reach = radio.range_limited ? radio.range : 0.0;
  return impairments;
}

Medium::Medium(int robots, std::unique_ptr<LossModel> loss, std::uint64_t seed,
               MediumImpairments impairments)
    : loss_(std::move(loss)),
      impairments_(impairments),
      rng_(medium_seed(seed, MediumStream::loss)),
      delay_rng_(medium_seed(seed, MediumStream::delay)),
      duplicate_rng_(medium_seed(seed, MediumStream::duplicate)),
      reorder_rng_(medium_seed(seed, MediumStream::reorder)),
      inboxes_(static_cast<std::size_t>(robots)) {}

void Medium::send(int step, std::span<const coord::Message> messages) {
  last_sent_from_ = pending_.size();
  pending_.insert(pending_.end(), messages.begin(), messages.end());
  pending_steps_.resize(pending_.size(), step + 1);
  totals_.sent += static_cast<long>(messages.size());
}

void Medium::send(int step, std::vector<coord::Message>&& messages) {
  last_sent_from_ = pending_.size();
  totals_.sent += static_cast<long>(messages.size());
  if (pending_.empty()) {
    pending_.swap(messages);
  } else {
    pending_.insert(pending_.end(), std::make_move_iterator(messages.begin()),
                    std::make_move_iterator(messages.end()));
    messages.clear();
  }
  pending_steps_.resize(pending_.size(), step + 1);
}

void Medium::decide(int step, const coord::Message& message, int index, coord::RobotId receiver) {
  const bool lost = loss_->lose(message, receiver, step, rng_);
  ++last_.receptions;
  if (lost) {
    ++last_.lost;
    receptions_.push_back({index, receiver, false});
    return;
  }
  // Extra steps beyond the first, uniform in 0..max_delay-1; none drawn without delay.
  const auto spread = static_cast<std::uint64_t>(std::max(1, impairments_.max_delay));
  const int extra = spread > 1 ? static_cast<int>(delay_rng_.below(spread)) : 0;
  if (extra == 0) {
    receptions_.push_back({index, receiver, true});
    ++last_.delivered;
    inboxes_[static_cast<std::size_t>(receiver)].push_back(static_cast<std::uint32_t>(index));
  } else {
    ++last_.delayed;
    held_.push_back({step + extra, receiver, message});
  }
  if (impairments_.duplicate > 0.0 && duplicate_rng_.chance(impairments_.duplicate)) {
    // The copy comes at least one step after the original.
    const int later = 1 + (spread > 1 ? static_cast<int>(duplicate_rng_.below(spread)) : 0);
    ++last_.duplicated;
    held_.push_back({step + extra + later, receiver, message});
  }
}

void Medium::decide_receivers(int step, const coord::Message& message, int index,
                              std::span<const bool> alive, std::span<const coord::Pose2> poses) {
  const int robots = static_cast<int>(inboxes_.size());
  const coord::RobotId sender = message.sender;
  const bool placed = !poses.empty() && sender >= 0 && sender < robots;
  const auto hears = [&](coord::RobotId receiver) {
    return receiver != sender && alive[static_cast<std::size_t>(receiver)] &&
           (!placed || in_reach(poses[static_cast<std::size_t>(sender)],
                                poses[static_cast<std::size_t>(receiver)], impairments_.reach));
  };
  if (message.receiver != coord::kBroadcast) {
    if (message.receiver >= 0 && message.receiver < robots && hears(message.receiver))
      decide(step, message, index, message.receiver);
    return;
  }
  if (placed && impairments_.search == ReachSearch::grid) {
    // The grid's robots within reach, ascending: the same as testing every robot below. A
    // sender's messages are consecutive, so its hearers are looked up once for all of them.
    if (hearers_of_ != sender) {
      grid_.within(sender, hearers_);
      hearers_of_ = sender;
    }
    for (const coord::RobotId receiver : hearers_) {
      if (receiver != sender && alive[static_cast<std::size_t>(receiver)])
        decide(step, message, index, receiver);
    }
    return;
  }
  for (coord::RobotId receiver = 0; receiver < robots; ++receiver) {
    if (hears(receiver)) decide(step, message, index, receiver);
  }
}

void Medium::deliver_held(int step, std::span<const bool> alive) {
  std::size_t kept = 0;
  for (std::size_t i = 0; i < held_.size(); ++i) {
    Held& copy = held_[i];
    if (copy.deliver_step > step) {
      // Never a self-move: it would empty the message's vectors (members, deps).
      if (kept != i) held_[kept] = std::move(copy);
      ++kept;
      continue;
    }
    if (!alive[copy.receiver]) {
      ++last_.expired;
      continue;
    }
    receptions_.push_back({static_cast<int>(due_.size()), copy.receiver, true});
    ++last_.delivered;
    inboxes_[static_cast<std::size_t>(copy.receiver)].push_back(
        static_cast<std::uint32_t>(due_.size()));
    due_.push_back(std::move(copy.message));
  }
  held_.resize(kept);
}

void Medium::shuffle_inboxes() {
  std::vector<std::size_t> order;
  for (auto& inbox : inboxes_) {
    if (inbox.size() < 2 || !reorder_rng_.chance(impairments_.reorder)) continue;
    order.resize(inbox.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    for (std::size_t i = order.size() - 1; i > 0; --i)
      std::swap(order[i], order[reorder_rng_.below(i + 1)]);
    shuffled_.clear();
    for (std::size_t i = 0; i < order.size(); ++i) {
      shuffled_.push_back(inbox[order[i]]);
      if (order[i] != i) ++last_.reordered;
    }
    inbox.swap(shuffled_);
  }
}

void Medium::deliver(int step, std::span<const bool> alive, std::span<const coord::Pose2> poses) {
  loss_->begin_step(step, poses);
  due_.clear();
  receptions_.clear();
  for (auto& inbox : inboxes_)
    inbox.clear();
  last_ = {};
  // Pending stays in send order; the due ones leave it in that order (all of them at once, as in
  // every step of a run, by taking the whole store over).
  if (std::all_of(pending_steps_.begin(), pending_steps_.end(), [&](int s) { return s <= step; })) {
    due_.swap(pending_);
    pending_steps_.clear();
  } else {
    std::size_t kept = 0;
    for (std::size_t i = 0; i < pending_.size(); ++i) {
      if (pending_steps_[i] <= step) {
        due_.push_back(std::move(pending_[i]));
      } else {
        if (kept != i) {
          pending_[kept] = std::move(pending_[i]);
          pending_steps_[kept] = pending_steps_[i];
        }
        ++kept;
      }
    }
    pending_.resize(kept);
    pending_steps_.resize(kept);
  }
  last_sent_from_ = pending_.size();
  const bool limited = impairments_.reach > 0.0 && poses.size() == inboxes_.size();
  if (limited && impairments_.search == ReachSearch::grid) grid_.build(poses, impairments_.reach);
  hearers_of_ = coord::kNone;
  const std::size_t on_time = due_.size();
  for (std::size_t index = 0; index < on_time; ++index) {
    decide_receivers(step, due_[index], static_cast<int>(index), alive,
                     limited ? poses : std::span<const coord::Pose2>{});
  }
  deliver_held(step, alive);
  if (impairments_.reorder > 0.0) shuffle_inboxes();
  totals_.receptions += last_.receptions;
  totals_.delivered += last_.delivered;
  totals_.lost += last_.lost;
  totals_.delayed += last_.delayed;
  totals_.duplicated += last_.duplicated;
  totals_.reordered += last_.reordered;
  totals_.expired += last_.expired;
}

}  // namespace cobuild::sim
