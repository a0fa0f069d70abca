// The radio medium: next-step delivery, broadcast and unicast, independent loss, counters.
#include <gtest/gtest.h>

#include "cobuild/sim/medium.hpp"

namespace cobuild::sim {
namespace {

coord::Message message(coord::RobotId sender, coord::RobotId receiver = coord::kBroadcast) {
  coord::Message m;
  m.type = coord::MessageType::query;
  m.sender = sender;
  m.receiver = receiver;
  return m;
}

const bool kAllAlive[4] = {true, true, true, true};

TEST(Medium, MessagesSentInOneStepAreDeliveredInTheNext) {
  Medium medium(4, std::make_unique<IndependentLoss>(0.0), 1);
  const coord::Message sent[] = {message(0)};
  medium.send(3, sent);
  medium.deliver(3, kAllAlive);
  EXPECT_TRUE(medium.receptions().empty());
  medium.deliver(4, kAllAlive);
  EXPECT_EQ(medium.receptions().size(), 3u);  // broadcast: everyone but the sender
  EXPECT_TRUE(medium.inbox(0).empty());
  for (coord::RobotId r = 1; r < 4; ++r)
    EXPECT_EQ(medium.inbox(r).size(), 1u);
  medium.deliver(5, kAllAlive);
  EXPECT_TRUE(medium.receptions().empty());
}

TEST(Medium, MessagesTakenOverArriveAsCopiedOnesDoAndComeBackEmpty) {
  // Two media, one given copies and one the messages themselves, through steps whose sends come
  // due together and one whose send is not yet due when the next delivery runs.
  Medium copied(4, std::make_unique<IndependentLoss>(0.5), 9);
  Medium taken(4, std::make_unique<IndependentLoss>(0.5), 9);
  for (int step = 1; step <= 6; ++step) {
    std::vector<coord::Message> sent = {message(step % 4), message((step + 1) % 4, step % 4)};
    sent[0].auction_id = step;
    copied.send(step, sent);
    taken.send(step, std::move(sent));
    EXPECT_TRUE(sent.empty());
    ASSERT_EQ(taken.last_sent().size(), 2u);
    EXPECT_EQ(taken.last_sent()[0].auction_id, step);
    const int at = step == 3 ? step : step + 1;  // step 3's send is not due at step 3
    copied.deliver(at, kAllAlive);
    taken.deliver(at, kAllAlive);
    ASSERT_EQ(copied.receptions().size(), taken.receptions().size()) << "step " << step;
    for (std::size_t i = 0; i < copied.receptions().size(); ++i) {
      EXPECT_EQ(copied.receptions()[i].receiver, taken.receptions()[i].receiver);
      EXPECT_EQ(copied.receptions()[i].delivered, taken.receptions()[i].delivered);
    }
    for (coord::RobotId r = 0; r < 4; ++r) {
      ASSERT_EQ(copied.inbox(r).size(), taken.inbox(r).size());
      for (std::size_t k = 0; k < copied.inbox(r).size(); ++k)
        EXPECT_EQ(copied.inbox(r)[k].auction_id, taken.inbox(r)[k].auction_id);
    }
  }
  EXPECT_EQ(copied.totals().receptions, taken.totals().receptions);
  EXPECT_EQ(copied.totals().sent, 12);
}

TEST(Medium, UnicastReachesOnlyItsReceiver) {
  Medium medium(4, std::make_unique<IndependentLoss>(0.0), 1);
  const coord::Message sent[] = {message(1, 2)};
  medium.send(1, sent);
  medium.deliver(2, kAllAlive);
  ASSERT_EQ(medium.receptions().size(), 1u);
  EXPECT_EQ(medium.receptions()[0].receiver, 2);
  EXPECT_EQ(medium.inbox(2).size(), 1u);
  EXPECT_TRUE(medium.inbox(3).empty());
}

TEST(Medium, CrashedRobotsReceiveNothingAndAreNotCountedAsReceptions) {
  Medium medium(4, std::make_unique<IndependentLoss>(0.0), 1);
  const coord::Message sent[] = {message(0), message(0, 3)};
  medium.send(1, sent);
  const bool alive[4] = {true, true, false, false};
  medium.deliver(2, alive);
  EXPECT_EQ(medium.last_step().receptions, 1);  // only robot 1, for the broadcast
  EXPECT_TRUE(medium.inbox(2).empty());
  EXPECT_TRUE(medium.inbox(3).empty());
}

MediumCounters run_loss(double loss, int steps) {
  Medium medium(4, std::make_unique<IndependentLoss>(loss), 42);
  const coord::Message sent[] = {message(0), message(1), message(2, 3)};
  for (int step = 1; step <= steps; ++step) {
    medium.deliver(step, kAllAlive);
    medium.send(step, sent);
  }
  medium.deliver(steps + 1, kAllAlive);
  return medium.totals();
}

TEST(Medium, LossZeroDeliversEveryReception) {
  const MediumCounters c = run_loss(0.0, 100);
  EXPECT_EQ(c.sent, 300);
  EXPECT_EQ(c.receptions, 700);
  EXPECT_EQ(c.delivered, 700);
  EXPECT_EQ(c.lost, 0);
}

TEST(Medium, LossOneDeliversNothing) {
  const MediumCounters c = run_loss(1.0, 100);
  EXPECT_EQ(c.receptions, 700);
  EXPECT_EQ(c.delivered, 0);
  EXPECT_EQ(c.lost, 700);
}

TEST(Medium, EachReceiverLosesEachMessageIndependentlyWithTheLossRate) {
  const MediumCounters c = run_loss(0.3, 2000);  // 14000 receptions
  EXPECT_EQ(c.receptions, c.delivered + c.lost);
  const double rate = static_cast<double>(c.lost) / static_cast<double>(c.receptions);
  EXPECT_NEAR(rate, 0.3, 0.015);  // > 3.5 standard deviations
}

TEST(Medium, LossesAreTheSameForTheSameSeed) {
  const MediumCounters a = run_loss(0.5, 50);
  const MediumCounters b = run_loss(0.5, 50);
  EXPECT_EQ(a.lost, b.lost);
}

// Other loss models plug in: here one that loses everything sent to robots more than 5 m away
// (delay, duplication and reordering are the medium's own: radio_test.cpp).
class RangeLoss final : public LossModel {
 public:
  void begin_step(int, std::span<const coord::Pose2> poses) override {
    poses_.assign(poses.begin(), poses.end());
  }
  bool lose(const coord::Message& message, coord::RobotId receiver, int, coord::Rng&) override {
    const coord::Pose2& a = poses_[message.sender];
    const coord::Pose2& b = poses_[receiver];
    return (a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) > 25.0;
  }

 private:
  std::vector<coord::Pose2> poses_;
};

TEST(Medium, LossModelsPlugIn) {
  Medium medium(4, std::make_unique<RangeLoss>(), 1);
  const coord::Pose2 poses[4] = {{0, 0, 0}, {3, 0, 0}, {10, 0, 0}, {0, 4, 0}};
  const coord::Message sent[] = {message(0)};
  medium.send(1, sent);
  medium.deliver(2, kAllAlive, poses);
  EXPECT_EQ(medium.last_step().delivered, 2);  // robots 1 and 3
  EXPECT_EQ(medium.last_step().lost, 1);       // robot 2, 10 m away
  EXPECT_TRUE(medium.inbox(2).empty());
}

}  // namespace
}  // namespace cobuild::sim
