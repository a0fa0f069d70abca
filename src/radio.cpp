// The radio's loss models (docs/radio.md).
#include "cobuild/sim/radio.hpp"

#include <algorithm>
#include <cmath>

namespace cobuild::sim {

std::string_view radio_model_name(RadioModel model) {
  switch (model) {
    case RadioModel::independent:
      return "independent";
    case RadioModel::gilbert_elliott:
      return "gilbert_elliott";
    case RadioModel::distance:
      return "distance";
  }
  return "independent";
}

std::string_view burst_scope_name(BurstScope scope) {
  return scope == BurstScope::link ? "link" : "receiver";
}

std::uint64_t medium_seed(std::uint64_t run_seed, MediumStream stream) {
  return coord::derive_seed(run_seed, coord::Stream::medium, static_cast<std::uint64_t>(stream));
}

GilbertElliottChain gilbert_elliott_chain(double loss, double burst_length) {
  GilbertElliottChain chain;
  const double length = std::max(1.0, burst_length);
  chain.to_good = 1.0 / length;
  // A good stay lasts at least one step, so the bad state's share is at most L / (L + 1); a mean
  // loss above it keeps good stays at one step and lets the good state lose the rest.
  const double most_bad = length / (length + 1.0);
  if (loss <= most_bad) {
    chain.to_bad = loss >= 1.0 ? 1.0 : loss * chain.to_good / (1.0 - loss);
    chain.good_loss = 0.0;
  } else {
    chain.to_bad = 1.0;
    chain.good_loss = std::min(1.0, (loss - most_bad) / (1.0 - most_bad));
  }
  const double moves = chain.to_bad + chain.to_good;
  chain.bad_share = moves > 0.0 ? chain.to_bad / moves : 0.0;
  return chain;
}

GilbertElliottLoss::GilbertElliottLoss(double loss, double burst_length, BurstScope scope,
                                       int robots, std::uint64_t run_seed)
    : chain_(gilbert_elliott_chain(loss, burst_length)),
      scope_(scope),
      robots_(robots),
      rng_(medium_seed(run_seed, MediumStream::bursts)) {
  const auto n = static_cast<std::size_t>(robots);
  bad_.assign(scope == BurstScope::link ? n * n : n, 0);
  for (auto& state : bad_)
    state = rng_.chance(chain_.bad_share) ? 1 : 0;
}

void GilbertElliottLoss::begin_step(int step, std::span<const coord::Pose2>) {
  // The channels start in the first step's state; each later step moves every channel once.
  if (step_ == 0) step_ = step;
  for (; step_ < step; ++step_) {
    for (auto& state : bad_) {
      const double u = rng_.uniform();
      state = state ? (u < chain_.to_good ? 0 : 1) : (u < chain_.to_bad ? 1 : 0);
    }
  }
}

std::size_t GilbertElliottLoss::channel(coord::RobotId sender, coord::RobotId receiver) const {
  const auto r = static_cast<std::size_t>(receiver);
  if (scope_ == BurstScope::receiver) return r;
  return static_cast<std::size_t>(sender) * static_cast<std::size_t>(robots_) + r;
}

bool GilbertElliottLoss::bad(coord::RobotId sender, coord::RobotId receiver) const {
  return bad_[channel(sender, receiver)] != 0;
}

bool GilbertElliottLoss::lose(const coord::Message& message, coord::RobotId receiver, int,
                              coord::Rng& rng) {
  if (message.sender < 0 || message.sender >= robots_ || receiver < 0 || receiver >= robots_) {
    return rng.chance(chain_.bad_share);
  }
  if (bad(message.sender, receiver)) return true;
  return chain_.good_loss > 0.0 && rng.chance(chain_.good_loss);
}

void DistanceLoss::begin_step(int, std::span<const coord::Pose2> poses) {
  poses_.assign(poses.begin(), poses.end());
}

double DistanceLoss::loss_at(double d) const {
  if (d > range_) return 1.0;
  if (loss_ <= 0.0) return 0.0;
  if (loss_ >= 1.0) return 1.0;
  const double u = (d / range_) * (d / range_);
  return std::pow(u, (1.0 - loss_) / loss_);
}

bool DistanceLoss::lose(const coord::Message& message, coord::RobotId receiver, int,
                        coord::Rng& rng) {
  double d = 0.0;  // poses unknown: sender and receiver count as together
  const auto count = static_cast<coord::RobotId>(poses_.size());
  if (message.sender >= 0 && message.sender < count && receiver >= 0 && receiver < count) {
    const coord::Pose2& a = poses_[static_cast<std::size_t>(message.sender)];
    const coord::Pose2& b = poses_[static_cast<std::size_t>(receiver)];
    d = std::hypot(a.x - b.x, a.y - b.y);
  }
  return rng.chance(loss_at(d));
}

std::unique_ptr<LossModel> make_loss_model(const RadioParams& radio, double loss, int robots,
                                           std::uint64_t run_seed) {
  switch (radio.model) {
    case RadioModel::gilbert_elliott:
      return std::make_unique<GilbertElliottLoss>(loss, radio.burst_length, radio.burst_scope,
                                                  robots, run_seed);
    case RadioModel::distance:
      return std::make_unique<DistanceLoss>(loss, radio.range);
    case RadioModel::independent:
      break;
  }
  return std::make_unique<IndependentLoss>(loss);
}

}  // namespace cobuild::sim
