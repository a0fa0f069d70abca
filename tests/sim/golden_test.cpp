// Golden trace hashes: the construction mission at 30 % loss with one crash, three seeds per
// backend and the paper variant. Any change of behaviour changes a hash; update the pinned values
// only deliberately, saying in the commit what changed and why.
#include <gtest/gtest.h>

#include <cinttypes>
#include <cstdio>
#include <string>

#include "cobuild/sim/run.hpp"
#include "cobuild/sim/scene.hpp"

namespace cobuild::sim {
namespace {

struct Golden {
  BackendKind backend;
  coord::ProtocolVariant variant;
  std::uint64_t seed;
  std::uint64_t hash;
};

std::string hex(std::uint64_t value) {
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%016" PRIx64, value);
  return buffer;
}

TEST(Golden, ConstructionMissionTraceHashesArePinned) {
  using coord::ProtocolVariant;
  const Golden pinned[] = {
      {BackendKind::kinematic, ProtocolVariant::robust, 1, 0x4059ead263bc61e2ULL},
      {BackendKind::kinematic, ProtocolVariant::robust, 2, 0x0ec97f7debdd7c08ULL},
      {BackendKind::kinematic, ProtocolVariant::robust, 3, 0x324f2268ca69884fULL},
      {BackendKind::kinematic, ProtocolVariant::paper, 1, 0xf779f51ada8029beULL},
      {BackendKind::box2d, ProtocolVariant::robust, 1, 0x7698c5ee48129d40ULL},
      {BackendKind::box2d, ProtocolVariant::robust, 2, 0x21f504155ae8cabcULL},
      {BackendKind::box2d, ProtocolVariant::robust, 3, 0x24ecbad9afa5e4cfULL},
  };
  const Scene scene = load_scene(std::string(COBUILD_SOURCE_DIR) + "/scenes/construction.toml");
  for (const Golden& g : pinned) {
    RunConfig config = default_config(scene);
    config.backend = g.backend;
    config.variant = g.variant;
    config.loss = 0.3;
    config.failures = 1;
    config.seed = g.seed;
    const RunMetrics metrics = run_mission(scene, config);
    EXPECT_EQ(hex(metrics.trace_hash), hex(g.hash))
        << backend_name(g.backend) << " " << coord::protocol_variant_name(g.variant) << " seed "
        << g.seed;
  }
}

}  // namespace
}  // namespace cobuild::sim
