#pragma once
// The radio's loss models and impairments (docs/radio.md): what `[radio] model = ...` selects.
// Every model's `loss` is its mean loss rate, so `--loss` sweeps the same quantity under any.
#include <cstdint>
#include <memory>
#include <span>
#include <string_view>
#include <vector>

#include "cobuild/coord/message.hpp"
#include "cobuild/coord/random.hpp"

namespace cobuild::sim {

enum class RadioModel : std::uint8_t { independent, gilbert_elliott, distance };
// Which receptions share one Gilbert-Elliott channel: one per ordered (sender, receiver) pair, or
// one per receiver (all it hears at once).
enum class BurstScope : std::uint8_t { link, receiver };

std::string_view radio_model_name(RadioModel model);
std::string_view burst_scope_name(BurstScope scope);

struct RadioParams {
  RadioModel model = RadioModel::independent;
  double loss = 0.0;          // mean probability each receiver loses each message
  double burst_length = 5.0;  // steps, gilbert_elliott: mean stay in the bad state (>= 1)
  BurstScope burst_scope = BurstScope::link;
  double range = 10.0;  // m, distance: every message beyond it is lost
  // Radios that reach `range` and no further, under any model: a robot beyond it does not hear
  // a message at all (no reception, no loss draw), found through a spatial index.
  bool range_limited = false;
  int max_delay = 1;       // steps: a message that is not lost arrives 1..max_delay steps later
  double duplicate = 0.0;  // probability a delivered message arrives once more, later
  double reorder = 0.0;    // probability a receiver's inbox of one step arrives shuffled
};

// The medium's random streams: derive_seed(seed, Stream::medium, index). Index 0 is the loss
// decision stream the independent model has always drawn from.
enum class MediumStream : std::uint64_t {
  loss = 0,
  delay = 1,
  duplicate = 2,
  reorder = 3,
  bursts = 4
};
std::uint64_t medium_seed(std::uint64_t run_seed, MediumStream stream);

class LossModel {
 public:
  virtual ~LossModel() = default;
  // Called once per delivery phase with every robot's pose (id order; empty when unknown), so
  // range- or state-based models can advance and decide per receiver.
  virtual void begin_step(int /*step*/, std::span<const coord::Pose2> /*poses*/) {}
  // Whether `receiver` loses `message` in `step`; `rng` is the medium's loss stream.
  virtual bool lose(const coord::Message& message, coord::RobotId receiver, int step,
                    coord::Rng& rng) = 0;
};

// Each receiver loses each message independently with probability `loss`.
class IndependentLoss final : public LossModel {
 public:
  explicit IndependentLoss(double loss) : loss_(loss) {}
  // No draw when the answer is certain: the loss stream has no other use, so a run whose loss is
  // 0 or 1 throughout decides the same without it.
  bool lose(const coord::Message&, coord::RobotId, int, coord::Rng& rng) override {
    if (loss_ <= 0.0 || loss_ >= 1.0) return loss_ >= 1.0;
    return rng.chance(loss_);
  }

 private:
  double loss_;
};

// The Gilbert-Elliott channel's transition and loss probabilities for a mean loss and a mean
// bad-state stay, per step (docs/radio.md): bad loses everything, good loses `good_loss`.
struct GilbertElliottChain {
  double to_bad = 0.0;     // P(good -> bad) per step
  double to_good = 1.0;    // P(bad -> good) per step = 1 / burst_length
  double good_loss = 0.0;  // loss in the good state: 0 unless loss > L / (L + 1)
  double bad_share = 0.0;  // stationary P(bad)
};
GilbertElliottChain gilbert_elliott_chain(double loss, double burst_length);

// Bursty loss: one two-state Markov channel per link (or receiver), advanced once per step from
// its own stream, starting in its stationary distribution.
class GilbertElliottLoss final : public LossModel {
 public:
  GilbertElliottLoss(double loss, double burst_length, BurstScope scope, int robots,
                     std::uint64_t run_seed);
  void begin_step(int step, std::span<const coord::Pose2> poses) override;
  bool lose(const coord::Message& message, coord::RobotId receiver, int step,
            coord::Rng& rng) override;
  // Whether the channel from `sender` to `receiver` is in its bad state (tests).
  bool bad(coord::RobotId sender, coord::RobotId receiver) const;

 private:
  std::size_t channel(coord::RobotId sender, coord::RobotId receiver) const;

  GilbertElliottChain chain_;
  BurstScope scope_;
  int robots_;
  coord::Rng rng_;
  std::vector<std::uint8_t> bad_;  // per channel
  int step_ = 0;                   // the step the channels are in
};

// Distance-dependent loss: a receiver further than `range` from the sender loses everything;
// within it the loss is u^((1 - loss) / loss), u = (d / range)^2, whose mean over receivers
// uniformly spread in the range's disc is `loss`.
class DistanceLoss final : public LossModel {
 public:
  DistanceLoss(double loss, double range) : loss_(loss), range_(range) {}
  void begin_step(int step, std::span<const coord::Pose2> poses) override;
  bool lose(const coord::Message& message, coord::RobotId receiver, int step,
            coord::Rng& rng) override;
  // The loss probability at distance `d` (m).
  double loss_at(double d) const;

 private:
  double loss_;
  double range_;  // m
  std::vector<coord::Pose2> poses_;
};

// The loss model `radio` describes, with mean loss `loss` (the run's, which may differ from
// radio.loss), for a team of `robots`.
std::unique_ptr<LossModel> make_loss_model(const RadioParams& radio, double loss, int robots,
                                           std::uint64_t run_seed);

}  // namespace cobuild::sim
