// The [[task]] section: the mission of the paper's section III.A, validated against the world and
// the team with a file line for every error.
#include <algorithm>
#include <functional>

#include "scene_internal.hpp"

namespace cobuild::sim::scene_detail {

namespace {

using coord::Mission;
using coord::Task;
using coord::TaskId;
using coord::TaskKind;

std::string id_range_text(std::string_view noun_plural, std::size_t count) {
  if (count == 0) return "the scene has no " + std::string(noun_plural);
  return "the scene's " + std::string(noun_plural) + " are 0.." + std::to_string(count - 1);
}

// Position in the array `key` of the dependency `dep` (the file order, for error lines).
std::size_t dependency_index(const Table& table, std::string_view key, TaskId dep) {
  const toml::node* node = table.find(key);
  const toml::array* array = node != nullptr ? node->as_array() : nullptr;
  if (array == nullptr) return 0;
  for (std::size_t i = 0; i < array->size(); ++i) {
    const auto* value = (*array)[i].as_integer();
    if (value != nullptr && value->get() == dep) return i;
  }
  return 0;
}

std::vector<TaskId> read_dependencies(const Table& table, std::string_view key,
                                      std::size_t task_count) {
  const toml::array* array = table.array(key, "an array of task ids");
  std::vector<TaskId> deps;
  if (array == nullptr) return deps;
  for (std::size_t i = 0; i < array->size(); ++i) {
    const std::string field = element_field(table, key, i);
    const int dep = read_integer(table.source(), (*array)[i], field, Bounds::any());
    if (dep < 0 || static_cast<std::size_t>(dep) >= task_count) {
      table.source().fail(
          line_of((*array)[i]), field,
          "unknown task id " + std::to_string(dep) + ": " + id_range_text("tasks", task_count));
    }
    if (std::find(deps.begin(), deps.end(), dep) != deps.end()) {
      table.source().fail(line_of((*array)[i]), field,
                          "task " + std::to_string(dep) + " is listed twice");
    }
    deps.push_back(dep);
  }
  // Stored in id order, whatever the file's order.
  std::sort(deps.begin(), deps.end());
  return deps;
}

Task read_task(const Table& table, TaskId id, const physics::WorldModel& world,
               std::size_t task_count, const CapabilityNames& capabilities) {
  Task task;
  task.id = id;
  const std::string kind = table.required_string("kind");
  if (kind == coord::task_kind_name(TaskKind::find)) {
    task.kind = TaskKind::find;
  } else if (kind == coord::task_kind_name(TaskKind::push)) {
    task.kind = TaskKind::push;
  } else {
    table.fail("kind", "unknown task kind '" + kind + "'; expected \"find\" or \"push\"");
  }
  task.name = table.string("name", "task " + std::to_string(id));
  if (task.name.empty()) table.fail("name", "expected a non-empty name");
  task.object = table.required_integer("object");
  if (task.object < 0 || static_cast<std::size_t>(task.object) >= world.objects.size()) {
    table.fail("object", "unknown object id " + std::to_string(task.object) + ": " +
                             id_range_text("objects", world.objects.size()));
  }
  task.hard_deps = read_dependencies(table, "hard", task_count);
  task.soft_deps = read_dependencies(table, "soft", task_count);
  for (const TaskId dep : task.soft_deps) {
    if (std::binary_search(task.hard_deps.begin(), task.hard_deps.end(), dep)) {
      const std::size_t index = dependency_index(table, "soft", dep);
      table.source().fail(element_line(table, "soft", index), element_field(table, "soft", index),
                          "task " + std::to_string(dep) +
                              " is already a hard dependency; list it in one of hard or soft");
    }
  }
  task.required_caps = read_capabilities(table, "capabilities", capabilities);
  task.required_robots =
      table.integer("robots", task.required_robots, Bounds::closed(1, kMaxRobots));
  return task;
}

// Hard and soft dependencies together must form no cycle; the first cycle found (in id order) is
// reported at the dependency entry that closes it, e.g. "task 3 -> 5 -> 3".
void reject_dependency_cycles(const Mission& mission, const std::vector<Table>& tables) {
  enum class Mark : std::uint8_t { unvisited, on_path, done };
  std::vector<Mark> marks(mission.tasks.size(), Mark::unvisited);
  std::vector<TaskId> path;
  const std::function<void(TaskId)> visit = [&](TaskId task) {
    marks[static_cast<std::size_t>(task)] = Mark::on_path;
    path.push_back(task);
    const Task& t = mission.tasks[static_cast<std::size_t>(task)];
    for (const bool hard : {true, false}) {
      for (const TaskId dep : hard ? t.hard_deps : t.soft_deps) {
        const Mark mark = marks[static_cast<std::size_t>(dep)];
        if (mark == Mark::on_path) {
          std::string cycle = "task";
          const auto start = std::find(path.begin(), path.end(), dep);
          for (auto it = start; it != path.end(); ++it) {
            cycle += (it == start ? " " : " -> ") + std::to_string(*it);
          }
          cycle += " -> " + std::to_string(dep);
          const Table& table = tables[static_cast<std::size_t>(task)];
          const std::string_view key = hard ? "hard" : "soft";
          const std::size_t index = dependency_index(table, key, dep);
          table.source().fail(element_line(table, key, index), element_field(table, key, index),
                              "dependency cycle " + cycle +
                                  " (a -> b: a depends on b); hard and soft dependencies "
                                  "together must be acyclic");
        }
        if (mark == Mark::unvisited) visit(dep);
      }
    }
    path.pop_back();
    marks[static_cast<std::size_t>(task)] = Mark::done;
  };
  for (std::size_t task = 0; task < mission.tasks.size(); ++task) {
    if (marks[task] == Mark::unvisited) visit(static_cast<TaskId>(task));
  }
}

// Every task needs enough robots of the team with all its capabilities.
void reject_infeasible_tasks(const Mission& mission, std::span<const coord::RobotSpec> team,
                             const std::vector<Table>& tables) {
  for (const Task& task : mission.tasks) {
    const Table& table = tables[static_cast<std::size_t>(task.id)];
    std::string capable;
    int count = 0;
    for (const auto& robot : team) {
      if (!robot.caps.covers(task.required_caps)) continue;
      if (count > 0) capable += ", ";
      capable += std::to_string(robot.id);
      ++count;
    }
    std::string caps(1, '[');
    caps += mission.capability_list(task.required_caps);
    caps += ']';
    if (count == 0) {
      table.fail("capabilities", "no robot of the team has all of the capabilities " + caps +
                                     ": the task cannot be done");
    }
    if (count < task.required_robots) {
      table.fail("robots", "the task needs " + std::to_string(task.required_robots) +
                               " robots with " + caps + " but the team has only " +
                               std::to_string(count) + " (robot" + (count == 1 ? " " : "s ") +
                               capable + ")");
    }
  }
}

// Tasks reachable from `task` through dependencies (hard only, or hard and soft).
std::vector<bool> reachable_dependencies(const Mission& mission, TaskId task, bool include_soft) {
  std::vector<bool> reached(mission.tasks.size(), false);
  std::vector<TaskId> pending = {task};
  while (!pending.empty()) {
    const Task& t = mission.tasks[static_cast<std::size_t>(pending.back())];
    pending.pop_back();
    auto follow = [&](const std::vector<TaskId>& deps) {
      for (const TaskId dep : deps) {
        if (reached[static_cast<std::size_t>(dep)]) continue;
        reached[static_cast<std::size_t>(dep)] = true;
        pending.push_back(dep);
      }
    };
    follow(t.hard_deps);
    if (include_soft) follow(t.soft_deps);
  }
  return reached;
}

// The world must be able to carry the mission out: one find and at most one push per object, a
// push only after its object is found, a coalition big enough for the block, and pushes ordered as
// the site's slots (a block in a shallower slot would stand in the way of a deeper one).
void reject_inconsistent_objects(const Mission& mission, const physics::WorldModel& world,
                                 const std::vector<Table>& tables) {
  std::vector<TaskId> finder(world.objects.size(), coord::kNone);
  std::vector<TaskId> pusher(world.objects.size(), coord::kNone);
  for (const Task& task : mission.tasks) {
    auto& owner =
        (task.kind == TaskKind::find ? finder : pusher)[static_cast<std::size_t>(task.object)];
    if (owner != coord::kNone) {
      tables[static_cast<std::size_t>(task.id)].fail(
          "object", "object " + std::to_string(task.object) + " already has a " +
                        std::string(coord::task_kind_name(task.kind)) + " task (task " +
                        std::to_string(owner) + "); expected one per object");
    }
    owner = task.id;
  }
  for (const Task& task : mission.tasks) {
    if (task.kind != TaskKind::push) continue;
    const Table& table = tables[static_cast<std::size_t>(task.id)];
    const auto& object = world.objects[static_cast<std::size_t>(task.object)];
    const TaskId find = finder[static_cast<std::size_t>(task.object)];
    if (find == coord::kNone) {
      table.fail("object", "no find task locates object " + std::to_string(task.object) + " (" +
                               object.name +
                               "); a push needs its object found first (robots learn positions "
                               "by searching, not from the scene)");
    }
    if (!reachable_dependencies(mission, task.id, false)[static_cast<std::size_t>(find)]) {
      table.fail("hard", "a push of object " + std::to_string(task.object) + " (" + object.name +
                             ") must have its find task " + std::to_string(find) +
                             " among its hard dependencies, directly or indirectly");
    }
    const auto& block = physics::kind_of(world, object);
    if (task.required_robots < block.robots_needed) {
      table.fail("robots", "expected at least " + std::to_string(block.robots_needed) +
                               " robots: object " + std::to_string(task.object) + " (" +
                               object.name + ") is a block of kind " + block.name +
                               ", which needs " + std::to_string(block.robots_needed) +
                               " to move; got " + std::to_string(task.required_robots));
    }
    // Construction order is per site: pushes into another site are not ordered against this one.
    const int order = physics::slot_of(world, object).order;
    const auto before = reachable_dependencies(mission, task.id, true);
    for (const Task& earlier : mission.tasks) {
      if (!before[static_cast<std::size_t>(earlier.id)] || earlier.kind != TaskKind::push) continue;
      const auto& earlier_object = world.objects[static_cast<std::size_t>(earlier.object)];
      if (earlier_object.site != object.site) continue;
      const int earlier_order = physics::slot_of(world, earlier_object).order;
      if (earlier_order > order) {
        table.fail("object", "pushes object " + std::to_string(task.object) + " into slot " +
                                 std::to_string(object.slot) + " (order " + std::to_string(order) +
                                 ") after task " + std::to_string(earlier.id) + " pushes object " +
                                 std::to_string(earlier.object) + " into slot " +
                                 std::to_string(earlier_object.slot) + " (order " +
                                 std::to_string(earlier_order) +
                                 "); expected dependencies to fill slots in their order");
      }
    }
  }
}

std::string_view scene_key_of(std::string_view mission_field) {
  if (mission_field == "hard_deps") return "hard";
  if (mission_field == "soft_deps") return "soft";
  if (mission_field == "required_caps") return "capabilities";
  if (mission_field == "required_robots") return "robots";
  return mission_field;
}

}  // namespace

coord::Mission read_mission(const Table& top, const physics::WorldModel& world,
                            std::span<const coord::RobotSpec> team,
                            const CapabilityNames& capabilities) {
  const auto tables = read_dense_entries(
      top, "task", "tasks", kMaxTasks,
      {"id", "name", "kind", "object", "hard", "soft", "capabilities", "robots"});
  if (tables.empty()) top.fail_missing("task", "at least one [[task]] table");
  Mission mission;
  mission.capability_names = capabilities.names;
  for (std::size_t id = 0; id < tables.size(); ++id) {
    mission.tasks.push_back(
        read_task(tables[id], static_cast<TaskId>(id), world, tables.size(), capabilities));
  }
  reject_dependency_cycles(mission, tables);
  reject_infeasible_tasks(mission, team, tables);
  reject_inconsistent_objects(mission, world, tables);
  reject_crowded_pushes(mission, world, team, tables);
  // coord's own mission check; the checks above already cover it with file lines, so an issue
  // here means coord knows a rule the loader does not.
  const auto issues = coord::validate_mission(mission, team);
  if (!issues.empty()) {
    const auto& issue = issues.front();
    if (issue.task >= 0 && static_cast<std::size_t>(issue.task) < tables.size()) {
      tables[static_cast<std::size_t>(issue.task)].fail(scene_key_of(issue.field), issue.message);
    }
    top.fail("task", issue.message);
  }
  return mission;
}

}  // namespace cobuild::sim::scene_detail
