#pragma once
// Crash-stop fault injection: which robots crash, drawn from the run's seed.
#include <cstdint>
#include <vector>

#include "cobuild/coord/types.hpp"

namespace cobuild::sim {

// `failures` distinct robots of 0..robots-1, uniformly without replacement from
// Stream::faults of `seed`, in id order. Throws std::invalid_argument unless
// 0 <= failures <= robots.
std::vector<coord::RobotId> pick_crashes(std::uint64_t seed, int robots, int failures);

}  // namespace cobuild::sim
