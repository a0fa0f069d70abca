// PLACEHOLDER (coord helper replaces): the agent.
#include "cobuild/coord/agent.hpp"

namespace cobuild::coord {
AgentState make_agent_state(const AgentModel& model) {
  AgentState s;
  s.tasks.resize(model.mission.tasks.size());
  s.robots.resize(model.team.size());
  return s;
}
StepOutput agent_step(const AgentModel&, AgentState&, const StepInput&) { return {}; }
}  // namespace cobuild::coord
