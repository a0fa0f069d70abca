// Push thresholds of the block kinds: a block needing k robots does not move for k - 1 robots
// pushing at full wheel force and does move for k (issue 3, "Blocks and site").
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>

#include "box2d/behaviours.hpp"
#include "box2d_test_world.hpp"

namespace cobuild::physics {
namespace {

using testing::add_block;
using testing::add_robot;
using testing::distance;
using testing::open_world;
using testing::push_command;

struct PushOutcome {
  double block_moved = 0.0;     // m
  double closer_to_slot = 0.0;  // m
  double robots_moved = 0.0;    // m, largest single robot displacement after contact
  double closest_gap = 1e9;     // m, smallest robot-to-block-face gap along the push, any sample
};

// Samples every sub-step window: how close any robot centre came to the block's rear face.
class GapSink final : public SubstepSink {
 public:
  GapSink(double half_x, double radius) : half_x_(half_x), radius_(radius) {}
  double sample_period() const override { return 1.0 / 60.0; }
  void on_substep(const WorldSnapshot& s) override {
    for (const RobotSnapshot& r : s.robots) {
      gap = std::min(gap, r.pose.x - s.blocks[0].pose.x - half_x_ - radius_);
    }
  }
  double gap = 1e9;

 private:
  double half_x_;
  double radius_;
};

// `pushers` robots of a coalition of `required` stand behind a block of `kind` (slot 6 m to the
// left) and push with the coalition synchronised for `steps` steps.
PushOutcome push_block(int kind, int pushers, int steps) {
  WorldModel world = open_world();
  const Vec2 block{10.0, 6.0};
  const Vec2 slot{2.5, 6.0};
  add_block(world, kind, block, slot);
  const BlockKindSpec& spec = world.block_kinds[kind];
  const int required = spec.robots_needed;
  const double lane = 0.54;
  for (int rank = 0; rank < pushers; ++rank) {
    const double offset = (rank - (required - 1) / 2.0) * lane;
    // Facing -x, just behind the block's +x face (the push goes towards -x).
    add_robot(world,
              Pose2{block.x + spec.half_extent.x + 0.55, block.y - offset, std::numbers::pi});
  }
  const coord::Mission mission = testing::find_and_push_mission(world);
  auto backend = make_box2d_backend(world, mission, 7);
  std::vector<coord::Command> commands;
  for (int rank = 0; rank < pushers; ++rank) {
    commands.push_back(push_command(1, required, rank, 0, block));
  }
  std::vector<Pose2> after_contact;
  GapSink sink(spec.half_extent.x, world.robot_kinds[0].radius);
  for (int step = 0; step < steps; ++step) {
    testing::relay(*backend, mission, commands);
    backend->act(commands, &sink);
    if (step == 2) {
      for (const RobotSnapshot& r : backend->snapshot().robots)
        after_contact.push_back(r.pose);
    }
  }
  const WorldSnapshot end = backend->snapshot();
  PushOutcome outcome;
  outcome.closest_gap = sink.gap;
  outcome.block_moved = distance(block, end.blocks[0].pose);
  outcome.closer_to_slot =
      distance(slot, Pose2{block.x, block.y, 0}) - distance(slot, end.blocks[0].pose);
  for (std::size_t i = 0; i < end.robots.size(); ++i) {
    outcome.robots_moved =
        std::max(outcome.robots_moved, distance(after_contact[i], end.robots[i].pose));
  }
  return outcome;
}

TEST(Box2dPush, BlockNeedingKRobotsMovesWithKRobotsForEveryKind) {
  for (int kind : {kBlockA, kBlockB, kBlockC}) {
    const int k = open_world().block_kinds[kind].robots_needed;
    const PushOutcome outcome = push_block(kind, k, 12);
    EXPECT_GT(outcome.closer_to_slot, 2.0)
        << "kind " << open_world().block_kinds[kind].name << " with " << k;
  }
}

TEST(Box2dPush, BlockNeedingKRobotsStaysForKMinusOneRobotsAtFullForce) {
  for (int kind : {kBlockA, kBlockB, kBlockC}) {
    const int k = open_world().block_kinds[kind].robots_needed;
    const PushOutcome outcome = push_block(kind, k - 1, 12);
    EXPECT_LT(outcome.block_moved, 0.03)
        << "kind " << open_world().block_kinds[kind].name << " with " << k - 1;
  }
}

TEST(Box2dPushStallClock, PusherThatNeverMeetsItsBlockCountsAsPressingAfterTheStallTime) {
  // Seen in 0/2/143 (no loss, two crashes) with a trial block-position estimate: a crashed robot
  // lay on one pusher's lane against the B's face, and that pusher drove into it and never
  // touched the B. While the stall clock waited for it to press on the block, the coalition
  // pushed for 140 s without moving it, to the run's end.
  using box2d::kStallTime;
  using box2d::presses_for_stall_clock;
  using box2d::PushPhase;
  const double began = 10.0;  // s
  EXPECT_FALSE(presses_for_stall_clock(PushPhase::push, false, began, began + 1.0))
      << "still closing in on the block";
  EXPECT_TRUE(presses_for_stall_clock(PushPhase::push, false, began, began + kStallTime + 0.1));
  EXPECT_TRUE(presses_for_stall_clock(PushPhase::push, true, began, began + 0.1));
  for (const PushPhase phase : {PushPhase::approach, PushPhase::align, PushPhase::ready,
                                PushPhase::paused, PushPhase::hold}) {
    EXPECT_FALSE(presses_for_stall_clock(phase, true, began, began + 2.0 * kStallTime))
        << "not pushing";
  }
}

TEST(Box2dPush, RobotPushingTooHeavyBlockDoesNotMoveIt) {
  // One robot against a B (needs two) and two against a C (needs three): the wheels are at
  // their force bound, the block holds and the robots neither pass into it nor shove it, also
  // through the stall re-approaches.
  for (int kind : {kBlockB, kBlockC}) {
    const int k = open_world().block_kinds[kind].robots_needed;
    const PushOutcome outcome = push_block(kind, k - 1, 15);
    EXPECT_LT(outcome.block_moved, 0.01) << open_world().block_kinds[kind].name;
    EXPECT_GT(outcome.closest_gap, -0.02) << open_world().block_kinds[kind].name;
  }
}

// Two robots side by side behind a B (needs two) at (10, 6), its slot 7.5 m to the left, and the
// coalition's commands for them (synchronised).
struct TwoPushersAtB {
  WorldModel world;
  Vec2 block{10.0, 6.0};
  coord::Mission mission;
  std::unique_ptr<WorldBackend> backend;
  std::vector<coord::Command> commands;
  void act() {
    testing::relay(*backend, mission, commands);
    backend->act(commands, nullptr);
  }
};

TwoPushersAtB two_pushers_at_b() {
  TwoPushersAtB t;
  t.world = open_world();
  add_block(t.world, kBlockB, t.block, Vec2{2.5, 6.0});
  const BlockKindSpec& spec = t.world.block_kinds[kBlockB];
  for (int rank = 0; rank < 2; ++rank) {
    const double offset = (rank - 0.5) * 0.54;
    add_robot(t.world,
              Pose2{t.block.x + spec.half_extent.x + 0.55, t.block.y - offset, std::numbers::pi});
  }
  t.mission = testing::find_and_push_mission(t.world);
  t.backend = make_box2d_backend(t.world, t.mission, 13);
  t.commands = {push_command(1, 2, 0, 0, t.block), push_command(1, 2, 1, 0, t.block)};
  return t;
}

TEST(Box2dPush, PushProgressNamesBothPushersAndCoastingAfterOneStopsIsNoProgress) {
  // Two robots push a B (needs two) up to speed: each step is progress by both. Then one stops
  // (its synchronisation withdrawn): the block slides on a little, braked by its friction less the
  // other's drive, which is no progress; and it comes to rest, which the one left cannot undo.
  TwoPushersAtB t = two_pushers_at_b();
  auto& backend = t.backend;
  std::vector<coord::Command>& commands = t.commands;
  int progress_by_both = 0;
  // One step more than the pushers take to line up: each hears the other is in place a step
  // later, by radio.
  for (int step = 0; step < 7; ++step) {
    t.act();
    for (const PushProgress& p : backend->last_push_progress()) {
      EXPECT_EQ(p.task, 1);
      if (p.pushers == std::vector<RobotId>{0, 1}) ++progress_by_both;
    }
  }
  EXPECT_GE(progress_by_both, 4) << "the two pushers' progress went unreported";
  commands[1].push_enabled = false;
  const Pose2 at_stop = backend->snapshot().blocks[0].pose;
  for (int step = 0; step < 6; ++step) {
    t.act();
    EXPECT_TRUE(backend->last_push_progress().empty()) << "step " << step << " after the stop";
  }
  const Pose2 rest = backend->snapshot().blocks[0].pose;
  EXPECT_GT(distance(at_stop, rest), 0.05) << "it did not coast at all";
  t.act();
  EXPECT_LT(distance(rest, backend->snapshot().blocks[0].pose), 0.01) << "one robot moved a B";
}

TEST(Box2dPush, ARobotPressedOnByABlockDrivesItOnlyWithItsWheelsTowardsIt) {
  // The push books count a robot of another task at the block as driving it by the part of its
  // wheels' impulse towards the block: a robot standing in the way of a block that slides into
  // it presses on it (the contact's impulse) with no drive at all.
  using box2d::impulse_towards;
  const Vec2 robot{0.0, 0.0};
  const Vec2 block{1.0, 0.0};
  EXPECT_EQ(impulse_towards(Vec2{}, robot, block), 0.0) << "standing still";
  EXPECT_DOUBLE_EQ(impulse_towards(Vec2{3.0, 4.0}, robot, block), 3.0) << "driving at it askew";
  EXPECT_LT(impulse_towards(Vec2{-2.0, 0.0}, robot, block), 0.0) << "backing away from it";
}

TEST(Box2dPush, PusherThatLosesSynchronisationMidPushWaitsAtTheBlockAndPushesOnSoon) {
  // A lost sync pauses a pusher where it is, pressed against the block (its push pose), instead
  // of sending it back to the waiting pose (and closing in again from there): once the sync is
  // back the push goes on within two steps.
  TwoPushersAtB t = two_pushers_at_b();
  auto& backend = t.backend;
  std::vector<coord::Command>& commands = t.commands;
  for (int step = 0; step < 5; ++step)
    t.act();
  commands[1].push_enabled = false;
  const double radius = t.world.robot_kinds[0].radius;
  const double half = t.world.block_kinds[kBlockB].half_extent.x;
  for (int step = 0; step < 3; ++step) {
    t.act();
    const WorldSnapshot s = backend->snapshot();
    const double gap = s.robots[1].pose.x - s.blocks[0].pose.x - half - radius;
    // Stopped at once, it lets the block coast on a little (about 0.1 m); it does not back off to
    // the waiting pose (0.3 m).
    EXPECT_LT(gap, 0.2) << "paused " << step + 1 << " s: it backed off the block";
    // Paused, it does not push at all (its wheel loops let go of the push at once).
    for (const PushProgress& p : backend->last_push_progress()) {
      EXPECT_EQ(std::count(p.pushers.begin(), p.pushers.end(), RobotId{1}), 0)
          << "paused " << step + 1 << " s: it still pushed";
    }
  }
  commands[1].push_enabled = true;
  const Pose2 resumed = backend->snapshot().blocks[0].pose;
  // It closes the gap the block coasted gently (a pusher meeting a block at speed shoves it
  // on), then pushes.
  t.act();
  t.act();
  EXPECT_GT(distance(resumed, backend->snapshot().blocks[0].pose), 0.2)
      << "the push did not go on within two steps of the sync's return";
}

TEST(Box2dPush, PusherPushingAloneStopsOnceFreshNewsSaysItsPartnerIsOnItsWay) {
  // A B's leader waits at its pose, its partner far off; the radio loses all the partner's news,
  // so after its wait the leader pushes alone (a partner long unheard may have crashed). Then the
  // partner's news comes through, saying it is on its way: the leader stops against the block
  // until it is there, instead of creeping the block on by itself.
  WorldModel world = open_world();
  const Vec2 block{10.0, 6.0};
  add_block(world, kBlockB, block, Vec2{2.5, 6.0});
  const double half = world.block_kinds[kBlockB].half_extent.x;
  add_robot(world, Pose2{block.x + half + 0.55, block.y + 0.27, std::numbers::pi});
  add_robot(world, Pose2{14.0, 11.0, std::numbers::pi});
  const coord::Mission mission = testing::find_and_push_mission(world);
  auto backend = make_box2d_backend(world, mission, 13);
  std::vector<coord::Command> commands = {push_command(1, 2, 0, 0, block),
                                          push_command(1, 2, 1, 0, block)};
  int step = 0;
  for (; step < 10; ++step) {
    testing::relay(*backend, mission, commands, step);
    commands[0].partners.clear();
    commands[0].partners_in_place = 0;
    commands[0].partners_pressing = 0;
    backend->act(commands, nullptr);
  }
  ASSERT_TRUE(backend->sense(0, step).status.pressing) << "the leader never pushed alone";
  testing::relay(*backend, mission, commands, step);
  ASSERT_FALSE(commands[0].partners.empty());
  ASSERT_FALSE(commands[0].partners[0].status.in_place);
  backend->act(commands, nullptr);
  EXPECT_FALSE(backend->sense(0, step + 1).status.pressing)
      << "it pushed on alone with its partner known to be on its way";
}

// Samples robot 0's speed along x (m/s) every sub-step window: the fastest it went.
class TopSpeedSink final : public SubstepSink {
 public:
  double sample_period() const override { return 1.0 / 60.0; }
  void on_substep(const WorldSnapshot& s) override {
    const double x = s.robots[0].pose.x;
    if (sampled_) top = std::max(top, std::abs(x - last_x_) / sample_period());
    last_x_ = x;
    sampled_ = true;
  }
  double top = 0.0;  // m/s

 private:
  double last_x_ = 0.0;
  bool sampled_ = false;
};

TEST(Box2dPush, PusherResumingAfterAPauseClosesTheGapGentlyAndDoesNotRamItsBlock) {
  // One pusher loses the sync mid-push and pauses; the other pushes on alone, which slides the
  // block on further before it stalls, and then pauses too. The sync comes back to the first
  // one only: it closes the gap at a creep (met at speed, even one robot nudges a B on, which
  // needs two) and presses on it, which alone at its full force does not move it.
  TwoPushersAtB t = two_pushers_at_b();
  for (int step = 0; step < 5; ++step)
    t.act();
  t.commands[0].push_enabled = false;
  for (int step = 0; step < 2; ++step)
    t.act();
  t.commands[1].push_enabled = false;
  t.act();
  const double radius = t.world.robot_kinds[0].radius;
  const double half = t.world.block_kinds[kBlockB].half_extent.x;
  const WorldSnapshot paused = t.backend->snapshot();
  const double gap = paused.robots[0].pose.x - paused.blocks[0].pose.x - half - radius;
  ASSERT_GT(gap, 0.05) << "the block did not slide away from the paused pusher";
  t.commands[0].push_enabled = true;
  TopSpeedSink sink;
  for (int step = 0; step < 3; ++step) {
    testing::relay(*t.backend, t.mission, t.commands);
    t.backend->act(t.commands, &sink);
    EXPECT_TRUE(t.backend->last_push_progress().empty())
        << "step " << step + 1 << " after the resume: the B moved with one pusher";
  }
  // Gently: 0.06 m/s plus 0.8 per metre left of the gap (closing_speed).
  EXPECT_LT(sink.top, 0.1 + 0.8 * gap) << "it closed a " << gap << " m gap at full speed";
  const WorldSnapshot after = t.backend->snapshot();
  EXPECT_LT(distance(paused.blocks[0].pose, after.blocks[0].pose), 0.01) << "it rammed the B on";
  EXPECT_LT(after.robots[0].pose.x - after.blocks[0].pose.x - half - radius, 0.01)
      << "it did not close the gap";
}

// The crashed robot 0 ended off the lanes of the coalition (rank lanes 2 r + 6 cm apart) pushing
// a block of `spec` from `block` towards `slot`, and the block came 2 m closer to it.
void expect_body_cleared_and_block_pushed(const WorldSnapshot& end, const BlockKindSpec& spec,
                                          double radius, Vec2 block, Vec2 slot) {
  const double lanes_half = (spec.robots_needed - 1) / 2.0 * (2.0 * radius + 0.06);
  EXPECT_GT(std::abs(end.robots[0].pose.y - block.y), lanes_half + 2.0 * radius)
      << "the crashed robot is still on the lanes";
  EXPECT_GT(distance(slot, Pose2{block.x, block.y, 0}) - distance(slot, end.blocks[0].pose), 2.0);
}

TEST(Box2dPush, CrashedRobotOnAPushLaneIsShovedOffAndTheLiveCoalitionPushesTheBlock) {
  // A robot crashed at the middle lane's waiting pose behind a C (needs three), facing the
  // block: its tyres hold it sideways with more grip than one robot's drive force, and with it
  // there the three live pushers have no room on the face. They shove it off the lanes together,
  // then push the block.
  WorldModel world = open_world();
  const Vec2 block{10.0, 6.0};
  const Vec2 slot{2.5, 6.0};
  add_block(world, kBlockC, block, slot);
  const BlockKindSpec& spec = world.block_kinds[kBlockC];
  const double radius = world.robot_kinds[0].radius;
  const Vec2 dead_at{block.x + spec.half_extent.x + radius + 0.32, block.y};
  add_robot(world, Pose2{dead_at.x, dead_at.y, std::numbers::pi});
  for (double y : {4.8, 6.0, 7.2}) {
    add_robot(world, Pose2{12.6, y, std::numbers::pi});
  }
  const WorldSnapshot end =
      testing::push_past_crashed_robot(world, spec.robots_needed, block, 11, 60)->snapshot();
  expect_body_cleared_and_block_pushed(end, spec, radius, block, slot);
}

TEST(Box2dPush, ShovingColumnIsLedByTheRobotNearestItsHeadNotByRank) {
  // A robot crashed on the top lane behind a C, two partners waiting on the other lanes and the
  // coalition's leader on the far side of the block. In rank order the leader would head the
  // column, and its partners, lined up behind the head's place, would bar its way there.
  WorldModel world = open_world(13.0);
  const Vec2 block{11.15, 6.0};
  const Vec2 slot{2.5, 6.0};
  add_block(world, kBlockC, block, slot);
  const BlockKindSpec& spec = world.block_kinds[kBlockC];
  const double radius = world.robot_kinds[0].radius;
  const double waiting_x = block.x + spec.half_extent.x + radius + 0.32;
  add_robot(world, Pose2{waiting_x, block.y + 0.5, std::numbers::pi});   // crashed
  add_robot(world, Pose2{9.5, 4.0, 0.0});                                // leader, rank 0
  add_robot(world, Pose2{waiting_x, block.y, std::numbers::pi});         // rank 1
  add_robot(world, Pose2{waiting_x, block.y - 0.56, std::numbers::pi});  // rank 2
  const WorldSnapshot end =
      testing::push_past_crashed_robot(world, spec.robots_needed, block, 5, 60)->snapshot();
  expect_body_cleared_and_block_pushed(end, spec, radius, block, slot);
}

}  // namespace
}  // namespace cobuild::physics

namespace cobuild::physics {
namespace {

struct NearSlotPush {
  coord::BodyTaskState state = coord::BodyTaskState::idle;  // after the last step
  double off_slot = 0.0;                                    // m, the A's centre from its slot
  bool unplaced = false;  // placed at the end of one step and not at the end of a later one
};

// An A at rest `offset` from its slot (x along the slot's entry lane, out of the site positive)
// and one robot 2 m behind it pushing it, for up to `steps` steps or until it reports done.
NearSlotPush push_from_near_slot(Vec2 offset, int steps) {
  WorldModel world = testing::open_world();
  const Vec2 slot{2.5, 6.0};
  const Vec2 block{slot.x + offset.x, slot.y + offset.y};
  testing::add_block(world, kBlockA, block, slot);
  testing::add_robot(world, Pose2{4.5, slot.y, std::numbers::pi});
  const coord::Mission mission = testing::find_and_push_mission(world);
  auto backend = make_box2d_backend(world, mission, 4);
  std::vector<coord::Command> commands = {testing::push_command(1, 1, 0, 0, block)};
  NearSlotPush out;
  bool was_placed = false;
  for (int step = 0; step < steps && out.state != coord::BodyTaskState::done; ++step) {
    testing::tell_crashed(*backend, commands);
    backend->act(commands, nullptr);
    out.state = backend->sense(0, step + 1).task_state;
    const bool placed = backend->tasks_done()[1];
    out.unplaced = out.unplaced || (was_placed && !placed);
    was_placed = placed;
  }
  out.off_slot = testing::distance(slot, backend->snapshot().blocks[0].pose);
  return out;
}

TEST(Box2dPush, BlockThatStopsNearTheToleranceEdgeIsPushedOnToTheSlot) {
  // An A at rest 0.22 m from its slot counts as placed (tolerance 0.25 m), but a knock would take
  // it out again: its pusher nudges it on to the slot before it reports the push done.
  const NearSlotPush push = push_from_near_slot(Vec2{0.22, 0.0}, 20);
  EXPECT_EQ(push.state, coord::BodyTaskState::done);
  EXPECT_LT(push.off_slot, 0.125);
  // Nudged in at under the resting speed, it stays placed all along (a placement counts once).
  EXPECT_FALSE(push.unplaced);
}

TEST(Box2dPush, BlockPlacedTooDeepInItsSlotIsNotPushedBackOut) {
  // An A rests 0.2 m beyond its slot (further in than the entry lane's end): pushing it back out
  // would need a pusher on its far side, where the site's back is. It counts as placed.
  const NearSlotPush push = push_from_near_slot(Vec2{-0.2, 0.0}, 5);
  EXPECT_EQ(push.state, coord::BodyTaskState::done);
}

TEST(Box2dPush, PlacedBlockWithACrashedRobotBesideItIsNotNudged) {
  // An A rests 0.2 m short of its slot's centre, within the tolerance, and the robot that pushed
  // it there died against it. Its successor would nudge it on by pushing through the body, which
  // can shove the block out of its slot or drag the body along: the block counts as placed.
  WorldModel world = open_world();
  const Vec2 slot{2.5, 6.0};
  const Vec2 block{slot.x + 0.2, slot.y};
  add_block(world, kBlockA, block, slot);
  const double half = world.block_kinds[kBlockA].half_extent.x;
  const double radius = world.robot_kinds[0].radius;
  add_robot(world, Pose2{block.x + half + radius + 0.01, slot.y, std::numbers::pi});  // crashed
  add_robot(world, Pose2{4.8, slot.y, std::numbers::pi});
  auto backend = testing::push_past_crashed_robot(world, 1, block, 3, 3);
  EXPECT_EQ(backend->sense(1, 3).task_state, coord::BodyTaskState::done);
  std::vector<coord::Command> commands = {coord::Command{}, push_command(1, 1, 0, 0, block)};
  for (int step = 0; step < 10; ++step) {
    testing::tell_crashed(*backend, commands);
    backend->act(commands, nullptr);
  }
  EXPECT_LT(distance(block, backend->snapshot().blocks[0].pose), 0.02) << "the block was pushed";
  EXPECT_TRUE(backend->tasks_done()[1]);
}

TEST(Box2dPush, BlockPlacedOffCentreAcrossItsLaneIsNotPushedOnFromTheSide) {
  // A B rests within tolerance of its slot but 0.15 m off it across its entry lane. Pushing it on
  // would mean a re-grip on its side face, between it and the B built beside it, and shoving that
  // one out of its slot: the coalition takes the placement as it is.
  WorldModel world = testing::open_world();
  const Vec2 slot{2.5, 6.0};
  const Vec2 block{slot.x - 0.05, slot.y - 0.15};
  testing::add_block(world, kBlockB, block, slot);
  const Vec2 beside{2.5, 4.6};
  testing::add_block(world, kBlockB, beside, beside);
  testing::add_robot(world, Pose2{4.0, 5.6, std::numbers::pi});
  testing::add_robot(world, Pose2{4.0, 6.2, std::numbers::pi});
  const coord::Mission mission = testing::find_and_push_mission(world);
  auto backend = make_box2d_backend(world, mission, 8);
  std::vector<coord::Command> commands = {testing::push_command(1, 2, 0, 0, block),
                                          testing::push_command(1, 2, 1, 0, block)};
  coord::BodyTaskState state = coord::BodyTaskState::idle;
  for (int step = 0; step < 20 && state != coord::BodyTaskState::done; ++step) {
    testing::tell_crashed(*backend, commands);
    backend->act(commands, nullptr);
    state = backend->sense(0, step + 1).task_state;
  }
  for (int step = 0; step < 10; ++step) {
    testing::tell_crashed(*backend, commands);
    backend->act(commands, nullptr);
  }
  EXPECT_EQ(state, coord::BodyTaskState::done);
  EXPECT_LT(testing::distance(beside, backend->snapshot().blocks[1].pose), 0.02);
  EXPECT_LT(testing::distance(slot, backend->snapshot().blocks[0].pose), 0.25);
}

TEST(Box2dPush, FindSeesABlockAnotherObjectWasOnceSeenAtOnceThatObjectIsBuilt) {
  // Blocks of a kind are interchangeable: A0's find reported the block at (10, 6), but A0's push
  // built another A, as the finder's agent knows. That old sighting must not hide the block from
  // the find of A1.
  WorldModel world = testing::open_world();
  const Vec2 far_block{10.0, 6.0};
  testing::add_block(world, kBlockA, Vec2{2.5, 5.0}, Vec2{2.5, 5.0});  // A0, built
  testing::add_block(world, kBlockA, far_block, Vec2{2.5, 7.0});       // A1
  testing::add_robot(world, Pose2{7.0, 6.0, 0.0});
  const coord::Mission mission = testing::find_and_push_mission(world);
  auto backend = make_box2d_backend(world, mission, 6);
  coord::Command find;
  find.task = 2;  // find A1
  find.role = coord::ExecutionRole::leader;
  find.known_objects.push_back(coord::ObjectSighting{0, far_block});
  find.completed = {0, 1};  // A0's find and push
  std::vector<coord::Command> commands = {find};
  coord::BodyReport report;
  for (int step = 0; step < 5 && !report.has_object_estimate; ++step) {
    testing::tell_crashed(*backend, commands);
    backend->act(commands, nullptr);
    report = backend->sense(0, step + 1);
  }
  ASSERT_TRUE(report.has_object_estimate);
  EXPECT_LT(
      std::hypot(report.object_estimate.x - far_block.x, report.object_estimate.y - far_block.y),
      0.5);
}

// A B (block 1) that drifted off its lane against another B (block 0) at `other`, 0.85 m below
// and 0.4 m to the right of it, with its slot `ahead` of it (0.4 m left, 0.55 m up): the face
// that pushes it straight at its slot has the other B behind it. Its two pushers push it for 30
// steps from 0.9 m to the right. Returns the world then.
WorldSnapshot push_b_beside_another(Vec2 other, Vec2 other_slot) {
  WorldModel world = open_world();
  add_block(world, kBlockB, other, other_slot);
  const Vec2 at{other.x + 0.4, other.y + 0.85};
  add_block(world, kBlockB, at, Vec2{at.x - 0.4, at.y + 0.55});
  add_robot(world, Pose2{at.x + 0.9, at.y - 0.25, std::numbers::pi});
  add_robot(world, Pose2{at.x + 0.9, at.y + 0.25, std::numbers::pi});
  const coord::Mission mission = testing::find_and_push_mission(world);
  auto backend = make_box2d_backend(world, mission, 4);
  std::vector<coord::Command> commands = {push_command(3, 2, 0, 1, at),
                                          push_command(3, 2, 1, 1, at)};
  for (int step = 0; step < 30; ++step) {
    testing::tell_crashed(*backend, commands);
    backend->act(commands, nullptr);
  }
  return backend->snapshot();
}

TEST(Box2dPush, BlockAgainstABuiltOneBesideItsSlotIsPushedOnAFaceItsPushersFitBehind) {
  // Its pushers take the face they fit behind and push it left, towards the slot, on that; the
  // built B stays in its slot. (They made for poses inside the built B and never pushed.)
  const Vec2 built{2.0, 5.0};
  const WorldSnapshot end = push_b_beside_another(built, built);
  EXPECT_LT(distance(built, end.blocks[0].pose), 0.05) << "the built B was shoved";
  EXPECT_LT(end.blocks[1].pose.x, built.x + 0.4 - 0.2) << "the B was not pushed";
}

TEST(Box2dPush, BlockAgainstAWaitingOneOutsideTheSiteIsPushedOnAFaceItsPushersFitBehind) {
  // As above, out in the open, the other B waiting there for its push. (Its pushers made for
  // poses inside the other B: seen in a run, 0.5 loss, 2 crashes, seed 42.)
  const Vec2 other{6.0, 4.0};
  const WorldSnapshot end = push_b_beside_another(other, Vec2{2.0, 5.0});
  EXPECT_LT(distance(other, end.blocks[0].pose), 0.05) << "the other B was shoved";
  EXPECT_LT(end.blocks[1].pose.x, other.x + 0.4 - 0.2) << "the B was not pushed";
}

TEST(Box2dPush, PusherThatSlidPastTheFaceEdgeOntoTheCornerMakesTheCoalitionRegrip) {
  // A B's face is 0.4 m wide either side of its middle, its pushers' lanes 0.28 m out. Seen in
  // runs (0.1 loss, 1 crash, seeds 97 and 128): a block knocked aside left a pusher at 0.55 m,
  // 0.27 m off its lane (within the 0.3 m a pusher may slip), pressing on the corner for 10 s. The
  // block went 0.6 m off its lane and came to rest against a built B short of its slot.
  using box2d::rides_the_corner;
  const double half = 0.4;
  EXPECT_TRUE(rides_the_corner(0.55, 0.28, half, true, false));
  EXPECT_TRUE(rides_the_corner(-0.55, -0.28, half, true, false));
  // On its lane, or off it but still on the face: it pushes the face.
  EXPECT_FALSE(rides_the_corner(0.28, 0.28, half, true, false));
  EXPECT_FALSE(rides_the_corner(half + 0.5 * box2d::kCornerSlip, 0.28, half, true, false));
  // Still closing in on its lane (its bumper has not met the block since the push began).
  EXPECT_FALSE(rides_the_corner(0.55, 0.28, half, false, false));
  // A lane past the edge (a formation wider than the face), or pushing through a crashed robot,
  // where the lanes are where the body is.
  EXPECT_FALSE(rides_the_corner(0.62, 0.56, half, true, false));
  EXPECT_FALSE(rides_the_corner(-0.55, -0.36, half, true, true));
}

TEST(Box2dPush, APusherClosesAGapGentlyUnlessItTrailsItsBlockByAFewCentimetres) {
  using box2d::closing_speed;
  const double full = 1.2;  // m/s
  // Not yet at the block: gently, slower the nearer it is.
  EXPECT_LT(closing_speed(false, 0.3, full), 0.35);
  EXPECT_LT(closing_speed(false, 0.02, full), closing_speed(false, 0.3, full));
  // Met it in this push and a few centimetres behind it: it keeps up with the block.
  EXPECT_EQ(closing_speed(true, 0.05, full), full);
  // Met it once, but half a metre back now (pushed off, or the block moved on and stopped): it
  // closes in gently again instead of ramming it.
  EXPECT_LT(closing_speed(true, 0.5, full), 0.5);
}

}  // namespace
}  // namespace cobuild::physics
