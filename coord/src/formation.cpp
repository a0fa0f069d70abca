// What a coalition's bodies share by radio; coordination only carries it.
// - The formation (body.hpp's Formation): the leader's body sets it, the leader's
//   synchronisation and max-cost heartbeats (a lone robot's execution heartbeat, and a handover)
//   carry it, a member's body gets the last one its agent heard. A member's body asks for a
//   re-grip in its execution message; the leader's body gets the request in its command.
// - Each body's status (in place, pressing) rides on its execution / sync / max-cost messages,
//   and every robot of the coalition counts its partners from the latest it heard.
// - Which block each coalition moves, from any formation heard (other coalitions' too).
// - How long ago each robot was heard at all, and which fell silent while they executed, so that
//   a body can tell a crashed robot from a live one standing still.
#include <algorithm>

#include "agent_internal.hpp"

namespace cobuild::coord::detail {

// A role on task `id` begins: a formation of another task is forgotten. One of the same task is
// kept (a member that leads after a handover goes on from the formation it followed).
void Agent::formation_for(TaskId id) {
  if (st_.formation_task == id) return;
  st_.formation = Formation{};
  st_.formation_task = id;
  st_.regrip_requested = false;
}

// A leader's body decides the formation of the coalition's task.
void Agent::absorb_body_formation() {
  const BodyReport& body = in_.body;
  if (st_.role != Role::leader || body.task != st_.role_task) return;
  formation_for(st_.role_task);
  if (body.formation.revision != 0) st_.formation = body.formation;
  if (body.regrip_wanted) st_.regrip_requested = true;
}

void Agent::attach_formation(Message& m) const {
  if (st_.formation_task == m.task) m.formation = st_.formation;
}

// A member takes the formation of its leader's messages, newer revisions only (a message that
// arrives late never rolls it back).
void Agent::learn_formation(const Message& m) {
  formation_for(m.task);
  if (m.formation.revision > st_.formation.revision) st_.formation = m.formation;
}

void Agent::note_regrip_request(const Message& m) {
  if (m.regrip && st_.formation_task == m.task) st_.regrip_requested = true;
}

void Agent::command_formation(Command& c) {
  c.formation = Formation{};
  c.regrip_requested = false;
  if (c.task == kNone || st_.formation_task != c.task) return;
  c.formation = st_.formation;
  if (st_.role == Role::leader) c.regrip_requested = st_.regrip_requested;
  st_.regrip_requested = false;
}

void Agent::attach_body_status(Message& m) const {
  if (in_.body.task != m.task) return;
  m.pose = in_.body.pose;
  m.body = in_.body.status;
}

void Agent::note_body_status(const Message& m) {
  if (!valid_robot(m.sender)) return;
  RobotBelief& r = robot(m.sender);
  r.status_task = m.task;
  r.status_step = step_;
  r.pose = m.pose;
  r.status = m.body;
}

// 0 for the leader, 1.. for the members in coalition (id) order.
int Agent::coalition_rank_of(RobotId r) const {
  const RobotId leader = st_.role == Role::leader ? self() : st_.leader;
  if (r == leader) return 0;
  int rank = 1;
  for (RobotId m : st_.coalition) {
    if (m == r) break;
    if (m != leader) ++rank;
  }
  return rank;
}

// News older than the sync hold is as good as none: a partner that fell silent is not counted.
void Agent::command_partner_status(Command& c) const {
  c.partners.clear();
  c.partners_in_place = 0;
  c.partners_pressing = 0;
  if (c.task == kNone) return;
  for (RobotId r : st_.coalition) {
    if (r == self() || !valid_robot(r)) continue;
    const RobotBelief& b = st_.robots[static_cast<std::size_t>(r)];
    if (b.status_task != c.task || step_ - b.status_step >= to_.sync_hold) continue;
    const int rank = coalition_rank_of(r);
    c.partners.push_back(PartnerNews{r, rank, b.pose, b.status, step_ - b.status_step});
    c.partners_in_place += b.status.in_place ? 1 : 0;
    c.partners_pressing += b.status.pressing ? 1 : 0;
  }
  std::sort(c.partners.begin(), c.partners.end(),
            [](const PartnerNews& a, const PartnerNews& b) { return a.robot < b.robot; });
}

void Agent::learn_claim(const Message& m) {
  if (m.formation.revision == 0 || m.formation.block < 0) return;
  TaskBelief& b = belief(m.task);
  if (m.step < b.claimed_step) return;  // a late message does not roll it back
  if (b.claimed_block < 0) {
    st_.claimed.insert(std::lower_bound(st_.claimed.begin(), st_.claimed.end(), m.task), m.task);
  }
  b.claimed_block = m.formation.block;
  b.claimed_step = m.step;
}

// Claims older than the sync hold are dropped, as the partners' news is: a coalition gone quiet
// may have let its block go.
void Agent::command_claims(Command& c) const {
  c.claims.clear();
  for (const TaskId id : st_.claimed) {  // ascending, as a walk over the tasks would be
    const TaskBelief& b = belief(id);
    if (completed(id) || step_ - b.claimed_step >= to_.sync_hold) continue;
    c.claims.push_back(BlockClaim{id, b.claimed_block, step_ - b.claimed_step});
  }
}

// Any message counts: the body tells a crashed robot (silent) from a live one standing still.
void Agent::command_heard(Command& c) const {
  c.heard_ago.assign(st_.robots.size(), -1);
  c.silent.clear();
  for (const RobotId id : st_.heard_robots) {
    const auto i = static_cast<std::size_t>(id);
    const RobotBelief& r = st_.robots[i];
    if (r.last_heard_step < 0 || id == self()) continue;
    const int ago = step_ - r.last_heard_step;
    c.heard_ago[i] = ago;
    const bool heartbeat_last = r.executing != kNone && r.status_step == r.last_heard_step &&
                                valid_task(r.status_task) && !completed(r.status_task);
    if (heartbeat_last && ago >= to_.member_timeout)
      c.silent.push_back(SilentRobot{id, ago, r.pose});
  }
}

}  // namespace cobuild::coord::detail
