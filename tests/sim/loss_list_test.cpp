// Sweep grid syntax: loss START:STOP:STEP / lists, failure lists and ranges.
#include <gtest/gtest.h>

#include <stdexcept>

#include "cobuild/sim/cli.hpp"

namespace cobuild::sim {
namespace {

TEST(SweepGrid, LossRangeIsInclusiveAndExact) {
  const std::vector<double> losses = parse_loss_list("0:1:0.1");
  ASSERT_EQ(losses.size(), 11u);
  EXPECT_EQ(losses[3], 0.3);
  EXPECT_EQ(losses[10], 1.0);
  EXPECT_EQ(parse_loss_list("0.2,0.5"), (std::vector<double>{0.2, 0.5}));
  EXPECT_EQ(parse_loss_list("0.7"), (std::vector<double>{0.7}));
}

TEST(SweepGrid, FailureListsAndRanges) {
  EXPECT_EQ(parse_count_list("0,1,2"), (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(parse_count_list("1:3"), (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(parse_count_list("4"), (std::vector<int>{4}));
}

TEST(SweepGrid, BadSyntaxIsRejected) {
  for (const char* text : {"", "0:1", "1:0:0.1", "0:1:-0.1", "0:1:x", "a", "0,,1", "1.1", "nan"}) {
    EXPECT_THROW(parse_loss_list(text), std::invalid_argument) << text;
  }
  for (const char* text : {"", "-1", "1.5", "3:1", "a", "1,", "1:2:3"}) {
    EXPECT_THROW(parse_count_list(text), std::invalid_argument) << text;
  }
}

}  // namespace
}  // namespace cobuild::sim
