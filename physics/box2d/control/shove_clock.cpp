#include "shove_clock.hpp"

namespace cobuild::physics::box2d {

void restart_shove_clock(ShoveClock& clock, double time, double way_left) {
  clock.stall_since = time;
  clock.moved_at = time;
  clock.way_left = way_left;
}

bool shove_gets_nowhere(ShoveClock& clock, double time, double way_left, bool engaged,
                        bool pinned) {
  const double since_tended = time - clock.tended_at;
  clock.tended_at = time;
  if (since_tended >= kShoveUntended || way_left < clock.way_left - kShoveProgress) {
    restart_shove_clock(clock, time, way_left);
  } else if (!engaged) {
    clock.stall_since += since_tended;  // the stall clock stands
  }
  return time - clock.stall_since > (pinned ? kPinnedStall : kShoveStall) ||
         time - clock.moved_at > kShoveLineUp;
}

void tend_without_shove(ShoveClock& clock, double time) {
  clock.tended_at = time;
}

}  // namespace cobuild::physics::box2d
