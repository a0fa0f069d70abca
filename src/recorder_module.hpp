#pragma once
// What the cobuild program and its recorder module share (private to sim): the module's two C
// entry points, and the stamp of the types that pass between them.
#include <string>

#include "cobuild/coord/agent.hpp"
#include "cobuild/coord/message.hpp"
#include "cobuild/coord/mission.hpp"
#include "cobuild/physics/world_model.hpp"
#include "cobuild/sim/recording.hpp"
#include "cobuild/sim/run.hpp"
#include "cobuild/sim/scene.hpp"

namespace cobuild::sim {

using RecorderAbiStamp = const char* (*)();
using RecorderFactory = RunObserver* (*)(const RecordOptions& options);
inline constexpr const char* kRecorderAbiSymbol = "cobuild_recorder_abi";
inline constexpr const char* kRecorderFactorySymbol = "cobuild_recorder_make";

// The compiler and the sizes of what crosses: a module built from other headers (an older
// install, another checkout) almost surely differs in one of them.
inline std::string detail_recorder_abi_stamp() {
  auto size = [](const char* name, std::size_t bytes) {
    return std::string(" ") + name + "=" + std::to_string(bytes);
  };
  return std::string("gcc ") + __VERSION__ + size("scene", sizeof(Scene)) +
         size("world", sizeof(physics::WorldModel)) +
         size("snapshot", sizeof(physics::WorldSnapshot)) +
         size("mission", sizeof(coord::Mission)) + size("agent", sizeof(coord::AgentState)) +
         size("message", sizeof(coord::Message)) + size("config", sizeof(RunConfig)) +
         size("step", sizeof(StepView)) + size("metrics", sizeof(RunMetrics)) +
         size("options", sizeof(RecordOptions));
}

}  // namespace cobuild::sim
