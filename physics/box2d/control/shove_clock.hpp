#pragma once
// The clocks by which a coalition gives up shoving a crashed robot off its lanes: pure functions
// of time and the body's way out, no world.
namespace cobuild::physics::box2d {

// The push's stall clock: the whole coalition pressing for this long must move the block 0.1 m,
// or it backs off and re-approaches.
inline constexpr double kStallTime = 4.0;  // s

// When a shove that does not get a crashed robot off is given up. The stall clock runs only
// while the column drives into the body: not while it makes its way there and lines up (a
// coalition waiting far off takes a while), nor while the coalition is away from the task (one
// that comes back, or a new one, starts it afresh). A shove that gets nowhere for longer, the
// column there or not, is given up as well: a column that cannot line up touches the body now and
// then, and each touch would stop its stall clock again.
constexpr double kShoveStall = 20.0;    // s driving into the body without 0.1 m of progress
constexpr double kShoveLineUp = 40.0;   // s without 0.1 m of progress, all time counted
constexpr double kShoveUntended = 1.0;  // s without a member at the shove: its clocks restart
constexpr double kShoveProgress = 0.1;  // m the body's way out shrinks by to count as progress
// A body pressed against a block along the way it is shoved (pinned) does not slide off it by
// and by: the column driving into it this long without progress gives it up.
constexpr double kPinnedStall = kStallTime;  // s
struct ShoveClock {
  double stall_since = 0.0;  // s, last progress (or start), less the time not driving into it
  double moved_at = 0.0;     // s, last progress (or start)
  double way_left = 0.0;     // m the body had to go then to be out of the way
  double tended_at = -1e9;   // s, last time a member worked at the shove
};

// The shove begins (or takes a new way) at `time`, the body `way_left` from out of the way. Its
// progress is that way shrinking: a body dragged along by a block, say, makes none.
void restart_shove_clock(ShoveClock& clock, double time, double way_left);
// A member works at the shove at `time`, the body `way_left` from out of the way and the column
// driving into it (`engaged`) or not, the body pressed against a block along the shove
// (`pinned`) or not. True once the shove gets nowhere: it is to be given up.
bool shove_gets_nowhere(ShoveClock& clock, double time, double way_left, bool engaged,
                        bool pinned = false);
// A member works at the task with no shove on: a shove begun later starts afresh only if the
// coalition was away meanwhile.
void tend_without_shove(ShoveClock& clock, double time);

}  // namespace cobuild::physics::box2d
