#include <gtest/gtest.h>

#include "cobuild/coord/types.hpp"

TEST(Capabilities, NamesRoundTrip) {
  using namespace cobuild::coord;
  for (int i = 0; i < kCapabilityCount; ++i) {
    const auto c = static_cast<Capability>(i);
    EXPECT_EQ(capability_from_name(capability_name(c)), c);
  }
  EXPECT_FALSE(capability_from_name("laser").has_value());
}
