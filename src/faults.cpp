#include "cobuild/sim/faults.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <string>

#include "cobuild/coord/random.hpp"

namespace cobuild::sim {

std::vector<coord::RobotId> pick_crashes(std::uint64_t seed, int robots, int failures) {
  if (failures < 0 || failures > robots) {
    throw std::invalid_argument("failures must be in [0, " + std::to_string(robots) +
                                "] (the team's size), got " + std::to_string(failures));
  }
  coord::Rng rng(coord::derive_seed(seed, coord::Stream::faults));
  std::vector<coord::RobotId> ids(static_cast<std::size_t>(robots));
  std::iota(ids.begin(), ids.end(), 0);
  // Partial Fisher-Yates: the first `failures` entries are a uniform sample without replacement.
  for (int i = 0; i < failures; ++i) {
    const auto j = static_cast<std::size_t>(i) + rng.below(static_cast<std::uint64_t>(robots - i));
    std::swap(ids[static_cast<std::size_t>(i)], ids[j]);
  }
  ids.resize(static_cast<std::size_t>(failures));
  std::sort(ids.begin(), ids.end());
  return ids;
}

}  // namespace cobuild::sim
