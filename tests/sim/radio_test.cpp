// The radio models' statistics (docs/radio.md): mean loss and mean burst length of the
// Gilbert-Elliott channel, the distance model's range and mean, delays within 1..d, duplicates
// and reordering counted, and every model determined by its seed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "cobuild/sim/medium.hpp"

namespace cobuild::sim {
namespace {

coord::Message message(coord::RobotId sender, coord::RobotId receiver = coord::kBroadcast,
                       int tag = 0) {
  coord::Message m;
  m.type = coord::MessageType::query;
  m.sender = sender;
  m.receiver = receiver;
  m.auction_id = tag;  // tells copies apart in the tests
  return m;
}

const bool kAllAlive[4] = {true, true, true, true};

// One message from robot 0 to robot 1 every step; the loss outcome of each, in step order.
std::vector<bool> link_losses(std::unique_ptr<LossModel> model, int steps, std::uint64_t seed) {
  Medium medium(2, std::move(model), seed);
  const coord::Message sent[] = {message(0, 1)};
  std::vector<bool> lost;
  for (int step = 1; step <= steps + 1; ++step) {
    medium.deliver(step, kAllAlive);
    if (step > 1) lost.push_back(medium.last_step().lost == 1);
    medium.send(step, sent);
  }
  return lost;
}

struct Runs {
  double loss = 0.0;        // share of outcomes lost
  double mean_burst = 0.0;  // mean length of runs of consecutive losses
};

Runs runs_of(const std::vector<bool>& lost) {
  long losses = 0, bursts = 0;
  for (std::size_t i = 0; i < lost.size(); ++i) {
    losses += lost[i] ? 1 : 0;
    if (lost[i] && (i == 0 || !lost[i - 1])) ++bursts;
  }
  return {static_cast<double>(losses) / static_cast<double>(lost.size()),
          bursts > 0 ? static_cast<double>(losses) / static_cast<double>(bursts) : 0.0};
}

std::vector<bool> gilbert_link(double loss, double burst, int steps, std::uint64_t seed = 7) {
  return link_losses(std::make_unique<GilbertElliottLoss>(loss, burst, BurstScope::link, 2, seed),
                     steps, seed);
}

TEST(GilbertElliott, ChainHasTheMeanLossAndBurstLengthAsked) {
  for (const double burst : {1.0, 2.0, 5.0, 20.0}) {
    for (const double loss : {0.0, 0.1, 0.3, 0.5, 0.8, 0.9, 0.95, 1.0}) {
      const GilbertElliottChain c = gilbert_elliott_chain(loss, burst);
      EXPECT_NEAR(c.bad_share + (1.0 - c.bad_share) * c.good_loss, loss, 1e-12)
          << "loss " << loss << " burst " << burst;
      EXPECT_NEAR(c.to_good, 1.0 / burst, 1e-12);
      EXPECT_GE(c.to_bad, 0.0);
      EXPECT_LE(c.to_bad, 1.0);
    }
  }
}

TEST(GilbertElliott, MeanLossAndMeanBurstLengthOverManySteps) {
  // Within the chain's exact range (loss <= L / (L + 1)) the loss runs are the bad stays.
  for (const auto& [loss, burst] : std::vector<std::pair<double, double>>{
           {0.1, 5.0}, {0.3, 5.0}, {0.5, 5.0}, {0.8, 5.0}, {0.3, 2.0}, {0.2, 10.0}}) {
    const Runs r = runs_of(gilbert_link(loss, burst, 400000));
    EXPECT_NEAR(r.loss, loss, 0.02) << "loss " << loss << " burst " << burst;
    EXPECT_NEAR(r.mean_burst, burst, 0.05 * burst) << "loss " << loss << " burst " << burst;
  }
}

TEST(GilbertElliott, AboveTheChainsRangeTheMeanLossHoldsAndBadStaysKeepTheirLength) {
  const double loss = 0.9, burst = 5.0;
  const Runs r = runs_of(gilbert_link(loss, burst, 400000));
  EXPECT_NEAR(r.loss, loss, 0.01);
  EXPECT_GT(r.mean_burst, burst);  // good steps lose too, so loss runs merge
  GilbertElliottLoss model(loss, burst, BurstScope::link, 2, 3);
  long bad_steps = 0, stays = 0;
  bool was_bad = false;
  for (int step = 1; step <= 400000; ++step) {
    model.begin_step(step, {});
    const bool bad = model.bad(0, 1);
    bad_steps += bad ? 1 : 0;
    if (bad && !was_bad) ++stays;
    was_bad = bad;
  }
  EXPECT_NEAR(static_cast<double>(bad_steps) / static_cast<double>(stays), burst, 0.05 * burst);
}

TEST(GilbertElliott, NoLossAndFullLossAreExact) {
  EXPECT_EQ(runs_of(gilbert_link(0.0, 5.0, 5000)).loss, 0.0);
  EXPECT_EQ(runs_of(gilbert_link(1.0, 5.0, 5000)).loss, 1.0);
}

TEST(IndependentLoss, NoLossAndFullLossAreExactAndDrawNothing) {
  for (const double loss : {0.0, 1.0}) {
    IndependentLoss model(loss);
    coord::Rng rng(3);
    const coord::Rng untouched = rng;
    for (int k = 0; k < 100; ++k)
      EXPECT_EQ(model.lose(message(0, 1), 1, 1, rng), loss == 1.0);
    coord::Rng copy = untouched;
    EXPECT_EQ(rng.next(), copy.next()) << "loss " << loss;  // no draw: certain answers
  }
  EXPECT_NEAR(runs_of(link_losses(std::make_unique<IndependentLoss>(0.3), 20000, 5)).loss, 0.3,
              0.02);
}

TEST(GilbertElliott, PerReceiverScopeLosesEverySenderTogether) {
  auto model = std::make_unique<GilbertElliottLoss>(0.4, 5.0, BurstScope::receiver, 3, 11);
  Medium medium(3, std::move(model), 11);
  const coord::Message sent[] = {message(0, 2), message(1, 2)};
  long lost_once = 0;
  long lost_both = 0;
  for (int step = 1; step <= 20000; ++step) {
    medium.deliver(step, kAllAlive);
    if (step > 1) {
      const auto rx = medium.receptions();
      ASSERT_EQ(rx.size(), 2u);
      EXPECT_EQ(rx[0].delivered, rx[1].delivered) << "step " << step;
      lost_once += !rx[0].delivered ? 1 : 0;
      lost_both += !rx[0].delivered && !rx[1].delivered ? 1 : 0;
    }
    medium.send(step, sent);
  }
  EXPECT_EQ(lost_once, lost_both);
  EXPECT_NEAR(static_cast<double>(lost_once) / 19999.0, 0.4, 0.03);
}

TEST(GilbertElliott, PerLinkScopeChannelsAreIndependent) {
  auto model = std::make_unique<GilbertElliottLoss>(0.4, 5.0, BurstScope::link, 3, 11);
  Medium medium(3, std::move(model), 11);
  const coord::Message sent[] = {message(0, 2), message(1, 2)};
  long differ = 0;
  for (int step = 1; step <= 20000; ++step) {
    medium.deliver(step, kAllAlive);
    if (step > 1 && medium.receptions()[0].delivered != medium.receptions()[1].delivered) ++differ;
    medium.send(step, sent);
  }
  // Two independent channels of loss 0.4 differ in 2 * 0.4 * 0.6 = 48 % of the steps.
  EXPECT_NEAR(static_cast<double>(differ) / 19999.0, 0.48, 0.03);
}

TEST(DistanceLoss, BeyondTheRangeEverythingIsLostAndCloseByLittle) {
  const DistanceLoss model(0.2, 5.0);
  EXPECT_EQ(model.loss_at(5.01), 1.0);
  EXPECT_EQ(model.loss_at(100.0), 1.0);
  EXPECT_EQ(model.loss_at(0.0), 0.0);
  EXPECT_LT(model.loss_at(2.5), 0.2);
  EXPECT_LT(model.loss_at(2.0), model.loss_at(4.0));
  EXPECT_EQ(DistanceLoss(0.0, 5.0).loss_at(4.99), 0.0);
  EXPECT_EQ(DistanceLoss(1.0, 5.0).loss_at(0.0), 1.0);
}

TEST(DistanceLoss, MeanLossOverReceiversSpreadInTheRangeIsTheLossAsked) {
  // Receivers uniformly in the range's disc: d = range * sqrt(u), u uniform.
  coord::Rng rng(5);
  for (const double loss : {0.1, 0.3, 0.5, 0.7, 0.9}) {
    auto model = std::make_unique<DistanceLoss>(loss, 4.0);
    DistanceLoss& ref = *model;
    Medium medium(2, std::move(model), 5);
    const coord::Message sent[] = {message(0, 1)};
    long lost = 0;
    const int steps = 100000;
    for (int step = 1; step <= steps + 1; ++step) {
      const double d = 4.0 * std::sqrt(rng.uniform());
      const coord::Pose2 poses[] = {{10.0, 10.0, 0.0}, {10.0 + d, 10.0, 0.0}};
      medium.deliver(step, kAllAlive, poses);
      lost += medium.last_step().lost;
      medium.send(step, sent);
    }
    EXPECT_NEAR(static_cast<double>(lost) / steps, loss, 0.01) << "loss " << loss;
    EXPECT_EQ(ref.loss_at(4.5), 1.0);
  }
}

TEST(DistanceLoss, ARobotOutOfRangeHearsNothing) {
  Medium medium(3, std::make_unique<DistanceLoss>(0.0, 3.0), 1);
  const coord::Pose2 poses[] = {{0.0, 0.0, 0.0}, {2.0, 0.0, 0.0}, {6.0, 0.0, 0.0}};
  const coord::Message sent[] = {message(0)};
  medium.send(1, sent);
  medium.deliver(2, kAllAlive, poses);
  EXPECT_EQ(medium.inbox(1).size(), 1u);
  EXPECT_TRUE(medium.inbox(2).empty());
  EXPECT_EQ(medium.last_step().lost, 1);
}

TEST(MediumDelay, EveryMessageArrivesOneToDStepsAfterSendingAndEachDelayOccurs) {
  MediumImpairments impairments;
  impairments.max_delay = 4;
  Medium medium(4, std::make_unique<IndependentLoss>(0.0), 3, impairments);
  std::map<int, long> delays;  // steps after sending -> copies
  const int steps = 2000;
  for (int step = 1; step <= steps + 4; ++step) {
    medium.deliver(step, kAllAlive);
    for (coord::RobotId r = 1; r < 4; ++r) {
      for (const coord::Message& m : medium.inbox(r))
        ++delays[step - m.step];
    }
    if (step <= steps) {
      coord::Message m = message(0);
      m.step = step;
      const coord::Message sent[] = {m};
      medium.send(step, sent);
    }
  }
  ASSERT_EQ(delays.size(), 4u);
  long total = 0;
  for (const auto& [delay, count] : delays) {
    EXPECT_GE(delay, 1);
    EXPECT_LE(delay, 4);
    EXPECT_NEAR(static_cast<double>(count) / (3.0 * steps), 0.25, 0.03) << "delay " << delay;
    total += count;
  }
  EXPECT_EQ(total, 3L * steps);
  EXPECT_EQ(medium.totals().delivered, 3L * steps);
  EXPECT_NEAR(static_cast<double>(medium.totals().delayed) / (3.0 * steps), 0.75, 0.03);
  EXPECT_EQ(medium.held(), 0u);
}

TEST(MediumDuplication, DuplicatesAreCountedAndArriveAfterTheOriginal) {
  MediumImpairments impairments;
  impairments.duplicate = 0.3;
  impairments.max_delay = 2;
  Medium medium(2, std::make_unique<IndependentLoss>(0.2), 9, impairments);
  std::map<int, int> copies;      // tag -> copies received
  std::map<int, int> first_step;  // tag -> step of the first copy
  const int steps = 5000;
  for (int step = 1; step <= steps + 6; ++step) {
    medium.deliver(step, kAllAlive);
    for (const coord::Message& m : medium.inbox(1)) {
      if (copies[m.auction_id]++ == 0) {
        first_step[m.auction_id] = step;
      } else {
        EXPECT_GT(step, first_step[m.auction_id]) << "a duplicate comes after its original";
      }
    }
    if (step <= steps) {
      const coord::Message sent[] = {message(0, 1, step)};
      medium.send(step, sent);
    }
  }
  const MediumCounters& c = medium.totals();
  long extra = 0;
  for (const auto& [tag, count] : copies) {
    EXPECT_LE(count, 2);
    extra += count - 1;
  }
  EXPECT_EQ(extra, c.duplicated);
  EXPECT_NEAR(static_cast<double>(c.duplicated) / static_cast<double>(c.receptions - c.lost), 0.3,
              0.03);
  EXPECT_EQ(c.receptions - c.lost + c.duplicated, c.delivered + c.expired);
}

TEST(MediumDuplication, HeldCopiesForACrashedReceiverExpire) {
  MediumImpairments impairments;
  impairments.max_delay = 5;
  impairments.duplicate = 1.0;
  Medium medium(2, std::make_unique<IndependentLoss>(0.0), 2, impairments);
  const coord::Message sent[] = {message(0, 1)};
  medium.send(1, sent);
  medium.deliver(2, kAllAlive);
  const bool crashed[2] = {true, false};
  for (int step = 3; step <= 20; ++step)
    medium.deliver(step, crashed);
  const MediumCounters& c = medium.totals();
  EXPECT_EQ(c.duplicated, 1);
  EXPECT_EQ(c.delivered + c.expired, 2);
  EXPECT_GE(c.expired, 1);
  EXPECT_EQ(medium.held(), 0u);
}

// Found by cobuild torture: compacting the held copies moved a copy onto itself, which emptied
// its members list, so a duplicated sync told a member it had been released.
TEST(MediumDuplication, HeldCopiesKeepTheirContents) {
  MediumImpairments impairments;
  impairments.duplicate = 1.0;
  impairments.max_delay = 3;
  Medium medium(2, std::make_unique<IndependentLoss>(0.0), 6, impairments);
  long checked = 0;
  for (int step = 1; step <= 300; ++step) {
    medium.deliver(step, kAllAlive);
    for (const coord::Message& m : medium.inbox(1)) {
      EXPECT_EQ(m.members, (std::vector<coord::RobotId>{0, 1})) << "step " << step;
      ++checked;
    }
    coord::Message m = message(0, 1, step);
    m.members = {0, 1};
    const coord::Message sent[] = {m};
    medium.send(step, sent);
  }
  EXPECT_GT(checked, 500);
}

TEST(MediumReorder, ShuffledInboxesHoldTheSameMessagesAndAreCounted) {
  MediumImpairments impairments;
  impairments.reorder = 1.0;
  Medium medium(2, std::make_unique<IndependentLoss>(0.0), 4, impairments);
  long out_of_order = 0;
  for (int step = 1; step <= 200; ++step) {
    medium.deliver(step, kAllAlive);
    const auto inbox = medium.inbox(1);
    if (step > 1) {
      ASSERT_EQ(inbox.size(), 5u);
      std::vector<int> tags;
      for (std::size_t i = 0; i < inbox.size(); ++i) {
        tags.push_back(inbox[i].auction_id);
        if (inbox[i].auction_id != static_cast<int>(i)) ++out_of_order;
      }
      std::sort(tags.begin(), tags.end());
      EXPECT_EQ(tags, (std::vector<int>{0, 1, 2, 3, 4}));
    }
    const coord::Message sent[] = {message(0, 1, 0), message(0, 1, 1), message(0, 1, 2),
                                   message(0, 1, 3), message(0, 1, 4)};
    medium.send(step, sent);
  }
  EXPECT_EQ(medium.totals().reordered, out_of_order);
  EXPECT_GT(out_of_order, 199 * 3);  // a random permutation of 5 moves 4 of them on average
}

TEST(MediumReorder, NoReorderKeepsSendOrder) {
  Medium medium(2, std::make_unique<IndependentLoss>(0.0), 4);
  const coord::Message sent[] = {message(0, 1, 0), message(0, 1, 1), message(0, 1, 2)};
  medium.send(1, sent);
  medium.deliver(2, kAllAlive);
  ASSERT_EQ(medium.inbox(1).size(), 3u);
  for (int i = 0; i < 3; ++i)
    EXPECT_EQ(medium.inbox(1)[static_cast<std::size_t>(i)].auction_id, i);
  EXPECT_EQ(medium.totals().reordered, 0);
}

// Everything one seed gives: the receptions' outcomes and every inbox's tags, step by step.
std::vector<int> history(const RadioParams& radio, std::uint64_t seed) {
  Medium medium(4, make_loss_model(radio, radio.loss, 4, seed), seed, impairments_of(radio));
  std::vector<int> out;
  const coord::Pose2 poses[] = {{0, 0, 0}, {3, 0, 0}, {0, 4, 0}, {6, 6, 0}};
  for (int step = 1; step <= 300; ++step) {
    medium.deliver(step, kAllAlive, poses);
    for (const Reception& rx : medium.receptions())
      out.push_back(rx.delivered ? rx.receiver : -1 - rx.receiver);
    for (coord::RobotId r = 0; r < 4; ++r) {
      for (const coord::Message& m : medium.inbox(r))
        out.push_back(m.auction_id);
    }
    const coord::Message sent[] = {message(0, coord::kBroadcast, step), message(2, 1, -step)};
    medium.send(step, sent);
  }
  return out;
}

TEST(RadioModels, EachModelIsDeterminedByTheSeed) {
  for (const RadioModel model :
       {RadioModel::independent, RadioModel::gilbert_elliott, RadioModel::distance}) {
    RadioParams radio;
    radio.model = model;
    radio.loss = 0.4;
    radio.range = 8.0;
    radio.max_delay = 3;
    radio.duplicate = 0.2;
    radio.reorder = 0.5;
    EXPECT_EQ(history(radio, 21), history(radio, 21)) << radio_model_name(model);
    EXPECT_NE(history(radio, 21), history(radio, 22)) << radio_model_name(model);
  }
}

TEST(RadioModels, ImpairmentsDrawFromTheirOwnStreams) {
  // Turning duplication on leaves the loss decisions of the independent model as they were.
  RadioParams plain;
  plain.loss = 0.5;
  RadioParams duplicating = plain;
  duplicating.duplicate = 0.5;
  auto decisions = [](const RadioParams& radio) {
    Medium medium(2, make_loss_model(radio, radio.loss, 2, 8), 8, impairments_of(radio));
    std::vector<long> lost;
    const coord::Message sent[] = {message(0, 1)};
    for (int step = 1; step <= 500; ++step) {
      medium.deliver(step, kAllAlive);
      lost.push_back(medium.last_step().lost);
      medium.send(step, sent);
    }
    return lost;
  };
  EXPECT_EQ(decisions(plain), decisions(duplicating));
}

}  // namespace
}  // namespace cobuild::sim
