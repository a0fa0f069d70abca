// PLACEHOLDER (coord helper replaces): mission validation and feasibility.
#include "cobuild/coord/mission.hpp"

namespace cobuild::coord {
std::vector<MissionIssue> validate_mission(const Mission&, std::span<const RobotSpec>) { return {}; }
bool mission_feasible(const Mission&, std::span<const RobotSpec>, const std::vector<bool>&) {
  return true;
}
int capable_robot_count(const Task& task, std::span<const RobotSpec> team) {
  int n = 0;
  for (const auto& r : team) n += r.caps.covers(task.required_caps) ? 1 : 0;
  return n;
}
}  // namespace cobuild::coord
