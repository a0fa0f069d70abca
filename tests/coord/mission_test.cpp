// Task model and mission validation (paper III.A), mission feasibility, names, the cost formula.
#include <gtest/gtest.h>

#include "cobuild/coord/cost.hpp"
#include "cobuild/coord/mission.hpp"
#include "cobuild/coord/testing/harness.hpp"

namespace cobuild::coord {
namespace {

using testing::caps;
using testing::make_task;

constexpr Capability kBlob = Capability::blob_finder;
constexpr Capability kSonar = Capability::sonar;
constexpr Capability kProdAC = Capability::prod_ac;
constexpr Capability kProdB = Capability::prod_b;

// The paper's Table 1 mission and Table 2 robots.
Mission table1() {
  const CapabilitySet find = caps({kBlob, kSonar});
  const CapabilitySet push_ac = caps({kBlob, kSonar, kProdAC});
  const CapabilitySet push_b = caps({kBlob, kSonar, kProdB});
  Mission m;
  for (int i = 0; i < 5; ++i)
    m.tasks.push_back(make_task(i, TaskKind::find, 1, {}, {}, find));
  m.tasks.push_back(make_task(5, TaskKind::push, 1, {0}, {}, push_ac));
  for (int i = 6; i < 9; ++i)
    m.tasks.push_back(make_task(i, TaskKind::push, 2, {i - 5}, {5}, push_b));
  m.tasks.push_back(make_task(9, TaskKind::push, 3, {4}, {6, 7, 8}, push_ac));
  return m;
}

std::vector<RobotSpec> table2() {
  std::vector<RobotSpec> team;
  for (int i = 0; i < 9; ++i) {
    CapabilitySet c = caps({kBlob, kSonar});
    if (i >= 1 && i <= 4) c.add(kProdAC);
    if (i >= 5 && i <= 7) c.add(kProdB);
    team.push_back({i, c});
  }
  return team;
}

bool has_issue(const std::vector<MissionIssue>& issues, const std::string& field,
               const std::string& fragment) {
  for (const MissionIssue& issue : issues) {
    if (issue.field == field && issue.message.find(fragment) != std::string::npos) return true;
  }
  return false;
}

TEST(TaskModel, PaperTable1MissionWithTable2RobotsIsValid) {
  EXPECT_TRUE(validate_mission(table1(), table2()).empty());
}

TEST(TaskModel, ValidationRejectsDependencyCycleOverHardAndSoftDependencies) {
  Mission m = table1();
  m.tasks[0].soft_deps.push_back(9);  // 9 -hard-> 4 ... 9 -soft-> 6 -hard-> 1; 0 -soft-> 9 -> ...
  m.tasks[5].soft_deps.push_back(9);  // 9 -soft-> 6 -soft-> 5 -soft-> 9
  EXPECT_TRUE(has_issue(validate_mission(m, table2()), "hard_deps", "cycle"));
}

TEST(TaskModel, ValidationRejectsUnknownDependencyIds) {
  Mission m = table1();
  m.tasks[5].hard_deps.push_back(42);
  m.tasks[6].soft_deps.push_back(-3);
  const auto issues = validate_mission(m, table2());
  EXPECT_TRUE(has_issue(issues, "hard_deps", "unknown dependency id 42"));
  EXPECT_TRUE(has_issue(issues, "soft_deps", "unknown dependency id -3"));
}

TEST(TaskModel, ValidationRejectsNonPositiveRobotCounts) {
  Mission m = table1();
  m.tasks[3].required_robots = 0;
  EXPECT_TRUE(has_issue(validate_mission(m, table2()), "required_robots", "positive"));
}

TEST(TaskModel, ValidationRejectsTasksNoRobotOfTheTeamCanDo) {
  std::vector<RobotSpec> team = table2();
  for (RobotSpec& r : team)
    r.caps.remove(kProdB);  // nobody can push B
  const auto issues = validate_mission(table1(), team);
  EXPECT_TRUE(has_issue(issues, "required_caps", "no robot"));
}

TEST(TaskModel, ValidationRejectsTasksNeedingMoreCapableRobotsThanTheTeamHas) {
  Mission m = table1();
  m.tasks[9].required_robots = 5;  // only robots 1-4 carry prod_ac
  EXPECT_TRUE(has_issue(validate_mission(m, table2()), "required_robots", "team has 4"));
}

TEST(TaskModel, ValidationRejectsIdsThatAreNotDense) {
  Mission m = table1();
  m.tasks[2].id = 7;
  EXPECT_TRUE(has_issue(validate_mission(m, table2()), "id", "expected 2"));
}

TEST(TaskModel, MissionFeasibleWhenSurvivorsCanStillDoEveryRemainingTask) {
  const Mission m = table1();
  std::vector<RobotSpec> team = table2();
  std::vector<bool> done(m.tasks.size(), false);
  EXPECT_TRUE(mission_feasible(m, team, done));
  // Two of the three prod_b robots crash: pushes of B need two of them.
  std::erase_if(team, [](const RobotSpec& r) { return r.id == 5 || r.id == 6; });
  EXPECT_FALSE(mission_feasible(m, team, done));
  // ... unless every B push is done already.
  done[6] = done[7] = done[8] = true;
  EXPECT_TRUE(mission_feasible(m, team, done));
  EXPECT_EQ(capable_robot_count(m.tasks[9], team), 4);
}

TEST(Cost, EnergyPlusSituationPlusTaskExchangeCost) {
  AgentParams p;
  p.reach_weight = 2.0;
  p.work_weight = 0.5;
  p.exchange_cost = 5.0;
  p.busy_cost = 20.0;
  const TaskEstimate e{true, 3.0, 4.0};
  EXPECT_DOUBLE_EQ(task_cost(p, e, true, false), 8.0);    // current task
  EXPECT_DOUBLE_EQ(task_cost(p, e, false, false), 13.0);  // exchange cost added
  EXPECT_DOUBLE_EQ(task_cost(p, e, false, true), 33.0);   // locked in another coalition
}

TEST(Names, RolesStatusesAndMessagesHaveReadableNames) {
  EXPECT_EQ(role_name(Role::auctioneer), "auctioneer");
  EXPECT_EQ(task_status_name(TaskStatus::under_execution), "under_execution");
  EXPECT_EQ(message_type_name(MessageType::join_request), "join_request");
  EXPECT_EQ(protocol_variant_name(ProtocolVariant::paper), "paper");
  const Mission paper;
  EXPECT_EQ(paper.capability("prod_b"), Capability::prod_b);
  EXPECT_FALSE(paper.capability("laser").has_value());
  EXPECT_EQ(paper.capability_list(caps({kProdB, kBlob})), "blob_finder,prod_b");
}

// Capabilities are names a mission declares; a set holds any number of their indices.
TEST(Capabilities, AMissionWithoutADeclarationHasThePapersFour) {
  const Mission m;
  EXPECT_EQ(m.capability_names,
            (std::vector<std::string>{"blob_finder", "sonar", "prod_ac", "prod_b"}));
  EXPECT_EQ(m.capability("blob_finder"), Capability::blob_finder);
  EXPECT_EQ(m.capability("sonar"), Capability::sonar);
  EXPECT_EQ(m.capability("prod_ac"), Capability::prod_ac);
  EXPECT_EQ(m.capability("prod_b"), Capability::prod_b);
}

TEST(Capabilities, SetsHoldMoreThanSixtyFourCapabilities) {
  CapabilitySet set;
  for (const int i : {0, 63, 64, 127, 128, 199})
    set.add(Capability(i));
  for (const int i : {0, 63, 64, 127, 128, 199})
    EXPECT_TRUE(set.has(Capability(i))) << i;
  for (const int i : {1, 62, 65, 126, 129, 198, 200, 1000, -1})
    EXPECT_FALSE(set.has(Capability(i))) << i;
  EXPECT_EQ(set.size(), 6);
  EXPECT_EQ(set.end_index(), 200);
  std::vector<int> members;
  for (const Capability c : set.members())
    members.push_back(c.index);
  EXPECT_EQ(members, (std::vector<int>{0, 63, 64, 127, 128, 199}));
}

TEST(Capabilities, CoversComparesEveryWord) {
  const CapabilitySet robot{Capability(1), Capability(70), Capability(140)};
  EXPECT_TRUE(robot.covers(CapabilitySet{}));
  EXPECT_TRUE(robot.covers(CapabilitySet{Capability(70)}));
  EXPECT_TRUE(robot.covers(CapabilitySet{Capability(1), Capability(140)}));
  EXPECT_FALSE(robot.covers(CapabilitySet{Capability(71)}));
  EXPECT_FALSE(robot.covers(CapabilitySet{Capability(1), Capability(200)}));  // beyond its words
  EXPECT_FALSE(robot.covers(CapabilitySet{Capability(0)}));
  EXPECT_FALSE(CapabilitySet{}.covers(robot));
}

TEST(Capabilities, EqualSetsCompareEqualWhateverTheirHistory) {
  CapabilitySet a{Capability(2), Capability(65)};
  CapabilitySet b{Capability(2)};
  EXPECT_NE(a, b);
  b.add(Capability(300));
  b.add(Capability(65));
  b.remove(Capability(300));  // trims the words it no longer needs
  EXPECT_EQ(a, b);
  a.remove(Capability(65));
  b.remove(Capability(65));
  EXPECT_EQ(a, (CapabilitySet{Capability(2)}));
  EXPECT_EQ(a, b);
  EXPECT_EQ(b.end_index(), 3);
  EXPECT_THROW(a.add(Capability(-1)), std::out_of_range);
}

TEST(Capabilities, ListsNameEachCapabilityInIndexOrder) {
  const std::vector<std::string> names = {"gripper", "sonar", "laser"};
  EXPECT_EQ(capability_list(CapabilitySet{Capability(2), Capability(0)}, names), "gripper,laser");
  EXPECT_EQ(capability_list(CapabilitySet{Capability(1), Capability(70)}, names), "sonar,#70");
  EXPECT_EQ(capability_list(CapabilitySet{}, names), "");
  EXPECT_EQ(find_capability(names, "laser"), Capability(2));
  EXPECT_FALSE(find_capability(names, "blob_finder").has_value());
}

TEST(TaskModel, ValidationRejectsUndeclaredCapabilities) {
  Mission m = table1();
  m.capability_names = {"blob_finder", "sonar", "prod_ac"};  // prod_b missing
  EXPECT_TRUE(has_issue(validate_mission(m, table2()), "required_caps", "declares only 3"));
  std::vector<RobotSpec> team = table2();
  for (RobotSpec& r : team)
    r.caps.remove(kProdB);
  for (Task& t : m.tasks)
    t.required_caps.remove(kProdB);
  EXPECT_TRUE(validate_mission(m, team).empty());
  team[0].caps.add(Capability(3));
  EXPECT_TRUE(has_issue(validate_mission(m, team), "team", "robot 0 has capability 3"));
}

TEST(TaskModel, ValidationRejectsDuplicateOrEmptyCapabilityNames) {
  Mission m = table1();
  m.capability_names = {"blob_finder", "sonar", "prod_ac", "prod_b", "sonar"};
  EXPECT_TRUE(
      has_issue(validate_mission(m, table2()), "capability_names", "'sonar' is declared twice"));
  m.capability_names = {"blob_finder", "sonar", "prod_ac", "prod_b", ""};
  EXPECT_TRUE(has_issue(validate_mission(m, table2()), "capability_names", "empty name"));
  m.capability_names.back() = "gripper";  // declared, used by nobody: fine
  EXPECT_TRUE(validate_mission(m, table2()).empty());
}

TEST(TaskModel, ManyCapabilitiesDecideFeasibility) {
  // 100 capabilities; the task needs the last one, which only robot 1 has.
  Mission m;
  m.capability_names.clear();
  for (int i = 0; i < 100; ++i) {
    m.capability_names.emplace_back("cap");
    m.capability_names.back() += std::to_string(i);
  }
  m.tasks.push_back(make_task(0, TaskKind::find, 1, {}, {}, CapabilitySet{Capability(99)}));
  const std::vector<RobotSpec> team = {{0, CapabilitySet{Capability(0), Capability(98)}},
                                       {1, CapabilitySet{Capability(99)}}};
  EXPECT_TRUE(validate_mission(m, team).empty());
  EXPECT_EQ(capable_robot_count(m.tasks[0], team), 1);
  EXPECT_FALSE(mission_feasible(m, std::span(team).first(1), {false}));
  EXPECT_TRUE(mission_feasible(m, team, {false}));
}

}  // namespace
}  // namespace cobuild::coord
