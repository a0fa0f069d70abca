// Crash-stop fault picker: exact count, distinct, id order, deterministic, uniform.
#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>

#include "cobuild/sim/faults.hpp"

namespace cobuild::sim {
namespace {

TEST(FaultPicker, PicksExactlyFailuresDistinctRobotsInIdOrder) {
  for (int failures = 0; failures <= 9; ++failures) {
    const auto picked = pick_crashes(11, 9, failures);
    ASSERT_EQ(static_cast<int>(picked.size()), failures);
    EXPECT_TRUE(std::is_sorted(picked.begin(), picked.end()));
    EXPECT_EQ(std::adjacent_find(picked.begin(), picked.end()), picked.end());
    for (int id : picked) {
      EXPECT_GE(id, 0);
      EXPECT_LT(id, 9);
    }
  }
}

TEST(FaultPicker, SameSeedSameRobots) {
  EXPECT_EQ(pick_crashes(5, 9, 2), pick_crashes(5, 9, 2));
  int differ = 0;
  for (std::uint64_t seed = 1; seed < 20; ++seed) {
    differ += pick_crashes(seed, 9, 2) != pick_crashes(seed + 100, 9, 2) ? 1 : 0;
  }
  EXPECT_GT(differ, 10);
}

TEST(FaultPicker, EveryRobotIsPickedAboutEquallyOften) {
  int counts[9] = {};
  const int seeds = 9000;
  for (int seed = 0; seed < seeds; ++seed) {
    for (int id : pick_crashes(static_cast<std::uint64_t>(seed), 9, 1))
      ++counts[id];
  }
  for (int c : counts)
    EXPECT_NEAR(c, seeds / 9, 120);  // ~4 standard deviations
}

TEST(FaultPicker, RejectsMoreFailuresThanRobots) {
  EXPECT_THROW(pick_crashes(1, 3, 4), std::invalid_argument);
  EXPECT_THROW(pick_crashes(1, 3, -1), std::invalid_argument);
}

}  // namespace
}  // namespace cobuild::sim
