// Robust batch_queries: one query message per robot and step listing the tasks it asks about,
// one status reply per such query listing only what the receiver knows, and the querier
// learning every answer of it as it would from single replies.
#include <gtest/gtest.h>

#include "cobuild/coord/testing/harness.hpp"

namespace cobuild::coord::testing {
namespace {

// `n` finds, ids 0..n-1, no dependencies.
Mission finds(int n) {
  Mission m;
  for (int i = 0; i < n; ++i)
    m.tasks.push_back(make_task(i, TaskKind::find, 1));
  return m;
}

AgentParams batching(AgentParams p = fixed_robust()) {
  p.robust.batch_queries = true;
  return p;
}

Message batch_query(RobotId sender, std::vector<TaskId> tasks) {
  Message m = msg(MessageType::query, sender, kNone);
  m.queried = std::move(tasks);
  return m;
}

// The same batch as its sender makes it: the list and its bit set of `tasks` words.
Message batch_query_with_words(RobotId sender, std::vector<TaskId> tasks, int task_count) {
  Message m = batch_query(sender, tasks);
  m.queried_words.assign(static_cast<std::size_t>(task_count + 63) / 64, 0);
  for (const TaskId t : tasks)
    m.queried_words[static_cast<std::size_t>(t) / 64] |= std::uint64_t{1} << (t % 64);
  return m;
}

StatusAnswer answer(TaskId task, TaskStatus status, RobotId leader = kNone) {
  StatusAnswer a;
  a.task = task;
  a.status = status;
  a.leader = leader;
  return a;
}

std::vector<TaskId> answered(const Message& reply) {
  std::vector<TaskId> ids;
  for (const StatusAnswer& a : reply.answers)
    ids.push_back(a.task);
  return ids;
}

TEST(BatchQueries, OneQueryPerStepListsEveryTaskAskedAboutInIdOrder) {
  Driver d(0, finds(4), uniform_team(3), batching());
  d.set_reach({-1.0, -1.0, -1.0, -1.0});  // auctions none, asks about every free one
  const auto queries = of_type(d.step().outbox, MessageType::query);
  ASSERT_EQ(queries.size(), 1u);
  EXPECT_EQ(queries[0].task, kNone);
  EXPECT_EQ(queries[0].receiver, kBroadcast);
  EXPECT_EQ(queries[0].queried, (std::vector<TaskId>{0, 1, 2, 3}));
  EXPECT_EQ(queries[0].queried_words, (std::vector<std::uint64_t>{0b1111}));
  // The query period holds per task, as without batches: nothing to ask the next step.
  EXPECT_TRUE(of_type(d.step().outbox, MessageType::query).empty());

  Driver single(0, finds(4), uniform_team(3), fixed_robust());
  single.set_reach({-1.0, -1.0, -1.0, -1.0});
  const auto singles = of_type(single.step().outbox, MessageType::query);
  ASSERT_EQ(singles.size(), 4u);
  for (const Message& q : singles)
    EXPECT_TRUE(q.queried.empty());
}

TEST(BatchQueries, EachStepsBatchListsOnlyThatStepsQueries) {
  AgentParams p = batching();
  p.query_period = 1;
  Driver d(0, finds(3), uniform_team(3), p);
  d.set_reach({-1.0, -1.0, -1.0});
  for (int step = 0; step < 3; ++step) {
    const auto queries = of_type(d.step().outbox, MessageType::query);
    ASSERT_EQ(queries.size(), 1u) << "step " << step;
    EXPECT_EQ(queries[0].queried, (std::vector<TaskId>{0, 1, 2})) << "step " << step;
  }
}

TEST(BatchQueries, ThePaperVariantIgnoresTheSwitch) {
  Driver d(0, finds(3), uniform_team(3), batching(paper_params()));
  d.set_reach({-1.0, -1.0, -1.0});
  const auto queries = of_type(d.step().outbox, MessageType::query);
  ASSERT_EQ(queries.size(), 3u);  // "send query messages for the tasks which are free"
  EXPECT_TRUE(queries[0].queried.empty());
}

TEST(BatchQueries, AReceiverAnswersWhatItKnowsInOneReplyAndNothingElse) {
  Driver d(1, finds(5), uniform_team(3), batching());
  d.step({offer(2, 3, {1}), msg(MessageType::completed, 2, 1)});
  ASSERT_EQ(d.state().role_task, 3);
  Driver from_words(1, finds(5), uniform_team(3), batching());
  from_words.step({offer(2, 3, {1}), msg(MessageType::completed, 2, 1)});
  const auto replies =
      of_type(d.step({batch_query(0, {0, 1, 2, 3, 4})}).outbox, MessageType::status_reply);
  const auto word_replies =
      of_type(from_words.step({batch_query_with_words(0, {0, 1, 2, 3, 4}, 5)}).outbox,
              MessageType::status_reply);
  ASSERT_EQ(replies.size(), 1u);
  ASSERT_EQ(word_replies.size(), 1u);
  EXPECT_EQ(word_replies[0].answers, replies[0].answers);
  const Message& r = replies[0];
  EXPECT_EQ(r.receiver, 0);
  EXPECT_EQ(answered(r), (std::vector<TaskId>{1, 3}));
  EXPECT_EQ(r.answers[0].status, TaskStatus::completed);
  EXPECT_EQ(r.answers[1].status, TaskStatus::under_execution);
  EXPECT_EQ(r.answers[1].leader, 1);
  EXPECT_EQ(r.answers[1].evidence_step, d.now() - 1);

  Driver knows_nothing(2, finds(5), uniform_team(3), batching());
  knows_nothing.set_reach(std::vector<double>(5, -1.0));
  EXPECT_TRUE(of_type(knows_nothing.step({batch_query(0, {0, 1, 2, 3, 4})}).outbox,
                      MessageType::status_reply)
                  .empty());
}

TEST(BatchQueries, TheAnswersAreTheSameFromEitherSide) {
  // A long batch against few known tasks is looked up from the known side, a short one
  // against many from the batch's, and a batch with its bit set a word at a time: all find
  // exactly the known tasks asked about.
  for (const std::vector<TaskId>& asked :
       {std::vector<TaskId>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9}, std::vector<TaskId>{3, 8, 9}}) {
    for (const int known : {1, 8}) {
      for (const bool words : {false, true}) {
        Driver d(1, finds(10), uniform_team(3), batching());
        d.set_reach(std::vector<double>(10, -1.0));  // no auction of its own to answer about
        std::vector<Message> completions;
        for (TaskId t = 0; t < known; ++t)
          completions.push_back(msg(MessageType::completed, 2, t));
        d.step(completions);
        const Message query = words ? batch_query_with_words(0, asked, 10) : batch_query(0, asked);
        const auto replies = of_type(d.step({query}).outbox, MessageType::status_reply);
        std::vector<TaskId> expected;
        for (const TaskId t : asked) {
          if (t < known) expected.push_back(t);
        }
        if (expected.empty()) {
          EXPECT_TRUE(replies.empty()) << asked.size() << " asked, " << known << " known";
          continue;
        }
        ASSERT_EQ(replies.size(), 1u) << asked.size() << " asked, " << known << " known";
        EXPECT_EQ(answered(replies[0]), expected)
            << asked.size() << " asked, " << known << " known";
      }
    }
  }
}

TEST(BatchQueries, TheQuerierLearnsEveryAnswerAsFromSingleReplies) {
  Driver d(0, finds(4), uniform_team(3), batching());
  d.set_reach({-1.0, -1.0, -1.0, -1.0});
  d.step();
  Message reply = msg(MessageType::status_reply, 1, kNone, 0);
  reply.answers = {answer(0, TaskStatus::completed), answer(2, TaskStatus::under_execution, 2),
                   answer(3, TaskStatus::under_auction, 1)};
  reply.answers[0].has_object = true;
  reply.answers[0].object = {3.0, 4.0};
  d.step({reply});
  EXPECT_EQ(d.state().tasks[0].status, TaskStatus::completed);
  EXPECT_TRUE(d.state().objects[0].known);
  EXPECT_EQ(d.state().objects[0].position.x, 3.0);
  EXPECT_EQ(d.state().tasks[1].status, TaskStatus::free);
  EXPECT_EQ(d.state().tasks[2].status, TaskStatus::under_execution);
  EXPECT_EQ(d.state().tasks[2].holder, 2);
  EXPECT_EQ(d.state().tasks[3].status, TaskStatus::under_auction);
  EXPECT_EQ(d.state().completed_tasks, (std::vector<TaskId>{0}));
}

TEST(BatchQueries, AnswersAboutUnknownTasksAreIgnored) {
  Driver d(0, finds(2), uniform_team(3), batching());
  Message reply = msg(MessageType::status_reply, 1, kNone, 0);
  reply.answers = {answer(7, TaskStatus::completed), answer(1, TaskStatus::completed)};
  const auto replies =
      of_type(d.step({reply, batch_query(2, {-3, 1, 9})}).outbox, MessageType::status_reply);
  EXPECT_EQ(d.state().completed_tasks, (std::vector<TaskId>{1}));
  ASSERT_EQ(replies.size(), 1u);
  EXPECT_EQ(answered(replies[0]), (std::vector<TaskId>{1}));
}

}  // namespace
}  // namespace cobuild::coord::testing
