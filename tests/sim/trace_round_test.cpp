// The trace hash quantises lengths with its own rounding: it must round as std::llround does.
#include <gtest/gtest.h>

#include <cmath>

#include "cobuild/coord/random.hpp"
#include "cobuild/sim/trace.hpp"

namespace cobuild::sim {
namespace {

long long reference(double x) {
  return std::llround(x);
}

TEST(TraceRound, RoundsAsLlroundOnHalvesAndTheirNeighbours) {
  for (double whole = -5.0; whole <= 5.0; whole += 1.0) {
    const double half = whole + 0.5;
    for (const double x : {whole, half, std::nextafter(half, -10.0), std::nextafter(half, 10.0),
                           whole + 0.25, whole - 0.25}) {
      EXPECT_EQ(TraceHasher::round_half_away(x), reference(x)) << x;
    }
  }
}

TEST(TraceRound, RoundsAsLlroundOnPositionsAndLargeValues) {
  coord::Rng rng(7);
  for (int i = 0; i < 100000; ++i) {
    const double x = rng.uniform(-2000.0, 2000.0) * 1e4;  // m, scaled as add_length does
    ASSERT_EQ(TraceHasher::round_half_away(x), reference(x)) << x;
  }
  for (const double x : {4503599627370495.5, 4503599627370496.0, -4503599627370497.0, 1e17, -1e17,
                         0.0, -0.0, 0.49999999999999994, -0.49999999999999994}) {
    EXPECT_EQ(TraceHasher::round_half_away(x), reference(x)) << x;
  }
}

}  // namespace
}  // namespace cobuild::sim
