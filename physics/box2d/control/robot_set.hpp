#pragma once
// A set of robots by id, for teams of any size: the ids kept sorted and unique. The sets it holds
// (partners standing at a block, crashed robots a route goes around) are a few robots, so a
// sorted vector beats a bitmap sized to the team.
#include <algorithm>
#include <vector>

#include "cobuild/coord/types.hpp"

namespace cobuild::physics::box2d::control {

class RobotSet {
 public:
  // Adds `id` (a no-op if it is in already).
  void insert(coord::RobotId id) {
    const auto at = std::lower_bound(ids_.begin(), ids_.end(), id);
    if (at == ids_.end() || *at != id) ids_.insert(at, id);
  }
  bool contains(coord::RobotId id) const {
    return std::binary_search(ids_.begin(), ids_.end(), id);
  }
  bool empty() const { return ids_.empty(); }
  void clear() { ids_.clear(); }
  const std::vector<coord::RobotId>& ids() const { return ids_; }  // ascending
  bool operator==(const RobotSet&) const = default;

 private:
  std::vector<coord::RobotId> ids_;
};

}  // namespace cobuild::physics::box2d::control
