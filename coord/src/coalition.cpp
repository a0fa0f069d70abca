// Coalition roles (III.B), synchronisation and failure detection (III.C), and coalition
// maintenance (III.F). The leader synchronises its members, broadcasts the coalition's max cost
// every execution step, adds robots that ask to join, releases the costliest surplus member and
// failed members, and cancels the coalition when it stays understaffed; members follow the
// leader's syncs with a countdown and query a silent leader.
#include <algorithm>

#include "agent_internal.hpp"

namespace cobuild::coord::detail {
namespace {

bool contains(const std::vector<RobotId>& ids, RobotId id) {
  return std::find(ids.begin(), ids.end(), id) != ids.end();
}

}  // namespace

void Agent::become_leader(TaskId id, const std::vector<RobotId>& coalition) {
  if (st_.role == Role::auctioneer) cancel_auction(st_.auction.task != id);
  st_.role = Role::leader;
  st_.role_task = id;
  st_.executing = id;
  st_.leader = self();
  formation_for(id);
  st_.released = task(id).required_robots <= 1;  // a coalition of one locks nobody in
  st_.handed_from = kNone;
  st_.members.clear();
  for (RobotId r : coalition) {
    if (r == self() || !valid_robot(r)) continue;
    if (std::any_of(st_.members.begin(), st_.members.end(),
                    [r](const CoalitionMember& c) { return c.robot == r; })) {
      continue;
    }
    st_.members.push_back({r, 0.0, step_, false});
  }
  std::sort(st_.members.begin(), st_.members.end(),
            [](const CoalitionMember& x, const CoalitionMember& y) { return x.robot < y.robot; });
  st_.countdown = to_.leader_countdown;
  st_.understaffed_steps = 0;
  st_.leader_since_step = step_;
  st_.join_task = kNone;
  st_.join_leader = kNone;  // its join request is answered or superseded: nobody else counts it
  std::erase_if(st_.pending_offers, [id](const Message& o) { return o.task == id; });
  set_status(id, TaskStatus::under_execution, self());
  st_.current_cost = cost_for(id);
  refresh_coalition_summary();
}

void Agent::become_member(TaskId id, RobotId leader, const std::vector<RobotId>& coalition) {
  if (st_.role == Role::auctioneer) cancel_auction(st_.auction.task != id);
  st_.role = Role::member;
  st_.role_task = id;
  st_.executing = id;
  st_.leader = leader;
  st_.released = false;
  // A new coalition: its leader's formation comes with its first sync.
  st_.formation = Formation{};
  st_.formation_task = id;
  st_.regrip_requested = false;
  st_.members.clear();
  st_.coalition = coalition;
  if (!contains(st_.coalition, leader)) st_.coalition.push_back(leader);
  if (!contains(st_.coalition, self())) st_.coalition.push_back(self());
  std::sort(st_.coalition.begin(), st_.coalition.end());
  st_.countdown = to_.coalition_countdown;
  st_.last_leader_contact_step = step_;
  st_.last_sync_step = -1000;
  st_.leader_since_step = step_;
  st_.join_task = kNone;
  st_.join_leader = kNone;
  std::erase_if(st_.pending_offers, [id](const Message& o) { return o.task == id; });
  set_status(id, TaskStatus::under_execution, leader);
  st_.current_cost = cost_for(id);
  Message accept = make(MessageType::accept, id, leader);
  accept.leader = leader;
  accept.cost = st_.current_cost;
  accept.members = st_.coalition;
  send(std::move(accept));
}

double Agent::coalition_max_cost() const {
  double max_cost = robust(ro().open_slots) ? 0.0 : st_.current_cost;
  for (const CoalitionMember& c : st_.members)
    max_cost = std::max(max_cost, c.cost);
  return max_cost;
}

// Surplus (III.F): the robot with the maximum cost leaves, the leader included, so what the
// leader advertises as the coalition's max cost (coalition_max_cost) is what a cheaper joiner
// replaces (Fig. 5). A costliest leader hands the coalition over. Returns true when it did.
bool Agent::release_surplus(int required) {
  while (static_cast<int>(st_.members.size()) + 1 > required) {
    std::size_t costliest = 0;
    for (std::size_t i = 1; i < st_.members.size(); ++i) {
      const CoalitionMember& c = st_.members[i];
      const CoalitionMember& worst = st_.members[costliest];
      if (c.cost > worst.cost || (c.cost == worst.cost && c.robot > worst.robot)) costliest = i;
    }
    const CoalitionMember& worst = st_.members[costliest];
    const bool leader_costliest =
        st_.current_cost > worst.cost || (st_.current_cost == worst.cost && self() > worst.robot);
    if (leader_costliest && !robust(ro().open_slots)) {
      hand_over();
      return true;
    }
    release_member(costliest);
  }
  return false;
}

// The leader releases itself: a broadcast release naming the cheapest member as the new leader
// and the coalition that stays (new leader first), so members follow it and bystanders update.
void Agent::hand_over() {
  const TaskId id = st_.role_task;
  std::size_t cheapest = 0;
  for (std::size_t i = 1; i < st_.members.size(); ++i) {
    const CoalitionMember& c = st_.members[i];
    const CoalitionMember& best = st_.members[cheapest];
    if (c.cost < best.cost || (c.cost == best.cost && c.robot < best.robot)) cheapest = i;
  }
  const RobotId successor = st_.members[cheapest].robot;
  Message handover = make(MessageType::release, id);
  handover.leader = successor;
  handover.members.push_back(successor);
  for (const CoalitionMember& c : st_.members) {
    if (c.robot != successor) handover.members.push_back(c.robot);
  }
  attach_object(handover, id);
  attach_formation(handover);
  send(std::move(handover));
  drop_role();
  set_status(id, TaskStatus::under_execution, successor);
  belief(id).left_step = step_;
}

// A handover (broadcast release naming another leader) for this robot's coalition: the named
// member leads, the others follow it; bystanders move the task's holder.
void Agent::on_handover(const Message& m) {
  const TaskId id = m.task;
  const bool mine = executing_role() && st_.role_task == id;
  robot(m.sender).executing = kNone;
  if (mine && st_.role == Role::member && st_.leader == m.sender) {
    if (contains(m.members, self())) learn_formation(m);
    if (m.leader == self()) {
      become_leader(id, m.members);
      st_.handed_from = m.sender;
    } else if (contains(m.members, self())) {
      st_.leader = m.leader;
      st_.coalition = m.members;
      std::sort(st_.coalition.begin(), st_.coalition.end());
      st_.countdown = to_.coalition_countdown;
      st_.last_leader_contact_step = step_;
    } else {
      drop_role();
      belief(id).left_step = step_;
    }
    return;
  }
  if (mine) return;
  const TaskBelief& b = belief(id);
  if (b.status == TaskStatus::under_execution && b.holder == m.sender) {
    set_status(id, TaskStatus::under_execution, m.leader);
  }
}

// A member that missed its leader's handover learns it from the new leader's sync: sent by a
// robot of its coalition that names itself leader and lists this robot but not the old leader.
bool Agent::handover_implied(const Message& m) const {
  return st_.role == Role::member && m.type == MessageType::sync && m.sender == m.leader &&
         m.sender != st_.leader && contains(st_.coalition, m.sender) &&
         contains(m.members, self()) && !contains(m.members, st_.leader);
}

void Agent::refresh_coalition_summary() {
  st_.coalition.clear();
  st_.coalition.push_back(self());
  for (const CoalitionMember& c : st_.members)
    st_.coalition.push_back(c.robot);
  std::sort(st_.coalition.begin(), st_.coalition.end());
}

void Agent::release_member(std::size_t index) {
  const RobotId r = st_.members[index].robot;
  send(make(MessageType::release, st_.role_task, r));
  robot(r).released_step = step_;
  st_.members.erase(st_.members.begin() + static_cast<std::ptrdiff_t>(index));
}

// "The leader getting join request message, directly adds the robot to the coalition."
void Agent::add_member(RobotId robot_id, double cost) {
  if (robot_id == self()) return;
  for (CoalitionMember& c : st_.members) {
    if (c.robot != robot_id) continue;
    c.cost = cost;
    c.last_update_step = step_;
    c.updated_since_sync = true;
    return;
  }
  st_.members.push_back({robot_id, cost, step_, true});
  std::sort(st_.members.begin(), st_.members.end(),
            [](const CoalitionMember& x, const CoalitionMember& y) { return x.robot < y.robot; });
  refresh_coalition_summary();
}

// Leader duties of Fig. 3 followed by the coalition maintenance process of III.F.
void Agent::leader_duties() {
  const TaskId id = st_.role_task;
  const int required = std::max(1, task(id).required_robots);
  st_.current_cost = cost_for(id);

  // Failure detection: a member whose execution / updated cost messages stopped has failed.
  // Paper: released "if there is enough number of members"; robust: always, its slot reopens.
  for (std::size_t i = st_.members.size(); i-- > 0;) {
    if (step_ - st_.members[i].last_update_step <= to_.member_timeout) continue;
    const bool enough_without = static_cast<int>(st_.members.size()) >= required;
    if (robust(ro().release_failed_always) || enough_without) release_member(i);
  }
  if (release_surplus(required)) return;
  refresh_coalition_summary();
  if (robust(ro().release_for_blocking_dependency) && release_for_blocking_dependency()) return;

  if (required == 1) {
    Message heartbeat = make(MessageType::execution, id);
    heartbeat.leader = self();
    heartbeat.cost = st_.current_cost;
    attach_object(heartbeat, id);
    attach_completed_deps(heartbeat, id);
    attach_formation(heartbeat);  // which block it moves, for the other coalitions
    attach_body_status(heartbeat);
    send(std::move(heartbeat));
    st_.synchronised = true;
    return;
  }

  const int size = static_cast<int>(st_.members.size()) + 1;
  const bool all_updated =
      !st_.members.empty() &&
      std::all_of(st_.members.begin(), st_.members.end(), [&](const CoalitionMember& c) {
        return robust(ro().sync_window > 0) ? step_ - c.last_update_step < to_.sync_window
                                            : c.updated_since_sync;
      });
  const double advertised =
      robust(ro().open_slots) && size < required ? kOpenSlotCost : coalition_max_cost();
  Message news = make(all_updated ? MessageType::sync : MessageType::max_cost, id);
  news.leader = self();
  news.cost = advertised;
  attach_object(news, id);
  attach_completed_deps(news, id);
  attach_formation(news);
  attach_body_status(news);
  news.members.reserve(st_.members.size() + 1);
  news.members.push_back(self());
  for (const CoalitionMember& c : st_.members)
    news.members.push_back(c.robot);
  if (all_updated) {
    st_.countdown = to_.leader_countdown;
    for (CoalitionMember& c : st_.members)
      c.updated_since_sync = false;
    st_.synchronised = true;
  } else if (st_.members.empty()) {
    st_.synchronised = false;  // |C| = 1: nothing to synchronise (Fig. 3), only maintenance
  } else {
    st_.synchronised = false;
    if (st_.countdown <= 0) {
      cancel_coalition();
      back_off();
      return;
    }
    --st_.countdown;
    if (!robust(ro().sync_as_offer)) news.members.clear();
  }
  send(std::move(news));

  // Too few members for too long: the coalition is cancelled.
  if (size < required && robust(ro().resolve_contention) && merge_into_understaffed()) return;
  if (size < required) {
    if (++st_.understaffed_steps > to_.understaffed_timeout) {
      cancel_coalition();
      back_off();
    }
  } else {
    st_.understaffed_steps = 0;
  }
}

// Member duties of Fig. 3.
void Agent::member_duties() {
  const TaskId id = st_.role_task;
  st_.current_cost = cost_for(id);
  const bool alive_news = robust(ro().leader_liveness) && leader_heard_this_step_;
  if (synced_this_step_ || alive_news) {
    st_.countdown = to_.coalition_countdown;
  } else if (st_.countdown <= 0) {
    leave_coalition(true);
    belief(id).silent_leave_step = step_;
    return;
  } else {
    if (step_ - st_.last_leader_contact_step > model_.params.leader_query_after) {
      Message query = make(MessageType::leader_query, id, st_.leader);
      query.leader = st_.leader;
      send(std::move(query));
    }
    --st_.countdown;
  }
  Message update = make(MessageType::execution, id);
  update.leader = st_.leader;
  update.cost = st_.current_cost;
  attach_object(update, id);
  attach_completed_deps(update, id);
  update.regrip = in_.body.task == id && in_.body.regrip_wanted;
  attach_body_status(update);
  send(std::move(update));
  // Push only while synchronised: the last sync is at most sync_hold steps old, so a member
  // stops soon after its leader stopped synchronising (cancelled, crashed or out of touch).
  st_.synchronised = step_ - st_.last_sync_step < to_.sync_hold;
}

void Agent::cancel_coalition() {
  const TaskId id = st_.role_task;
  send(make(MessageType::coalition_cancel, id));
  drop_role();
  set_status(id, TaskStatus::free, kNone);
  belief(id).left_step = step_;
}

void Agent::leave_coalition(bool tell_leader) {
  const TaskId id = st_.role_task;
  if (tell_leader && st_.leader != kNone) {
    // Robust: broadcast, so robots that also lost the leader drop the execution from their models.
    Message leave =
        make(MessageType::leave, id, robust(ro().leader_liveness) ? kBroadcast : st_.leader);
    leave.leader = st_.leader;
    send(std::move(leave));
  }
  drop_role();
  set_status(id, TaskStatus::free, kNone);
  belief(id).left_step = step_;
}

void Agent::drop_role() {
  if (st_.role == Role::auctioneer) st_.auction = Auction{};
  st_.role = Role::idle;
  st_.role_task = kNone;
  st_.executing = kNone;
  st_.leader = kNone;
  st_.coalition.clear();
  st_.members.clear();
  st_.synchronised = false;
  st_.released = true;
  st_.countdown = 0;
  st_.understaffed_steps = 0;
  st_.formation_task = kNone;
  st_.formation = Formation{};
}

// Robust sync_as_offer: a leader's sync / max cost naming this robot, or a member's accept /
// execution naming it leader, stands for the offer it missed.
void Agent::adopt_standing_offer(const Message& m) {
  const TaskId id = m.task;
  if (executing_role() || completed(id) || !can_do(id) || !hard_deps_done(id)) return;
  if (robust(ro().rejoin_guard) && step_ - belief(id).left_step <= to_.coalition_countdown &&
      !heard_again_after_silent_leave(m)) {
    return;
  }
  if (m.type == MessageType::sync || m.type == MessageType::max_cost) {
    if (m.sender != m.leader || !contains(m.members, self())) return;
    if (join_pending_elsewhere(id, m.sender)) return;
    become_member(id, m.sender, m.members);
    return;
  }
  if (m.leader != self() || join_pending_elsewhere(id, self())) return;
  std::vector<RobotId> coalition = m.members;
  if (!contains(coalition, m.sender)) coalition.push_back(m.sender);
  become_leader(id, coalition);
  add_member(m.sender, m.cost);
}

// Robust rejoin_guard: a robot that left its coalition because the leader fell silent (its own
// countdown, not a release, cancel or yield) takes a standing offer sent after it left: the
// sender is alive and still counts on it. Older messages (delayed, or stored) may come from a
// leader that crashed.
bool Agent::heard_again_after_silent_leave(const Message& m) const {
  const TaskBelief& b = belief(m.task);
  return b.left_step == b.silent_leave_step && m.step > b.left_step;
}

// Robust rejoin_guard: the leader a robot asked to join lists it at once, the leader of a
// coalition it left lately may still list it (the leave lost): no re-adopting that one meanwhile.
bool Agent::join_pending_elsewhere(TaskId id, RobotId leader) const {
  if (!robust(ro().rejoin_guard) || st_.join_task == kNone) return false;
  if (step_ - belief(id).left_step > 2 * to_.coalition_countdown) return false;
  return st_.join_task != id || st_.join_leader != leader;
}

// Robust sync_as_offer: a member asking this robot whether it leads the member's coalition holds
// the offer this robot missed (the auctioneer made it leader; the offer and the member's
// execution messages were lost). Unless it left or cancelled that task's coalition lately (then
// the query is stale, leader_liveness), it takes the lead. Returns true when it did.
bool Agent::adopt_from_leader_query(const Message& m) {
  const TaskId id = m.task;
  if (!robust(ro().sync_as_offer) || executing_role() || completed(id) || !can_do(id) ||
      !hard_deps_done(id) || join_pending_elsewhere(id, self())) {
    return false;
  }
  if (step_ - belief(id).left_step <= to_.coalition_countdown) return false;
  become_leader(id, {self(), m.sender});
  return true;
}

void Agent::on_coalition_message(const Message& m) {
  const TaskId id = m.task;
  const RobotId sender = m.sender;
  const bool mine = executing_role() && st_.role_task == id;
  switch (m.type) {
    case MessageType::execution:
    case MessageType::sync:
    case MessageType::max_cost: {
      note_body_status(m);
      on_execution_news(m);
      if (st_.role == Role::auctioneer && st_.auction.offering && st_.auction.task == id &&
          (sender == st_.auction.offered_leader || m.leader == st_.auction.offered_leader)) {
        leader_heard_this_step_ = true;
      }
      if (!mine) {
        if (robust(ro().sync_as_offer)) adopt_standing_offer(m);
        return;
      }
      if (handover_implied(m)) {
        st_.leader = m.sender;
        st_.coalition = m.members;
        std::sort(st_.coalition.begin(), st_.coalition.end());
      }
      // A member that missed the handover still names the old leader: an update, not a rival.
      const bool names_old_leader = st_.role == Role::leader && m.leader == st_.handed_from &&
                                    m.leader != kNone && m.sender != m.leader;
      // Parallel execution: the message names another leader for our task. Robust: only the
      // other leader's own messages count, a straggler of a dissolved coalition does not.
      if (m.leader != kNone && m.leader != st_.leader && !names_old_leader) {
        if (!robust(ro().resolve_contention) || sender == m.leader) {
          resolve_parallel_execution(m.leader);
        }
        return;
      }
      if (st_.role == Role::leader && m.type == MessageType::execution) {
        const bool member =
            std::any_of(st_.members.begin(), st_.members.end(),
                        [&](const CoalitionMember& c) { return c.robot == sender; });
        // A message sent before the member got its release is stale: it does not re-add it.
        const bool fresh =
            !robust(ro().stale_evidence_filter) || m.step > robot(sender).released_step;
        if (member || (robust(ro().sync_as_offer) && fresh)) {
          add_member(sender, m.cost);
          note_regrip_request(m);
        }
      } else if (st_.role == Role::member && sender == st_.leader) {
        leader_heard_this_step_ = true;
        st_.last_leader_contact_step = step_;
        if (m.type != MessageType::execution) learn_formation(m);
        if (m.type == MessageType::sync) {
          if (robust(ro().sync_as_offer) && !contains(m.members, self())) {
            drop_role();  // released, the release message was lost
            belief(id).left_step = step_;
            return;
          }
          synced_this_step_ = true;
          st_.last_sync_step = step_;
          st_.coalition = m.members;
          std::sort(st_.coalition.begin(), st_.coalition.end());
        }
      }
      return;
    }
    case MessageType::accept:
      if (mine && st_.role == Role::leader &&
          (!robust(ro().stale_evidence_filter) || m.step > robot(sender).released_step)) {
        add_member(sender, m.cost);
      } else if (!mine && robust(ro().sync_as_offer)) {
        adopt_standing_offer(m);
      }
      return;
    case MessageType::leave:
      if (mine && st_.role == Role::leader && m.leader == self()) {
        std::erase_if(st_.members, [&](const CoalitionMember& c) { return c.robot == sender; });
        refresh_coalition_summary();
      } else if (!mine && valid_robot(m.leader)) {
        TaskBelief& b = belief(id);
        if (b.status == TaskStatus::under_execution && b.holder == m.leader &&
            step_ - robot(m.leader).last_heard_step > to_.coalition_countdown) {
          set_status(id, TaskStatus::free, kNone);  // nobody hears that leader any more
        }
      }
      robot(sender).executing = kNone;
      return;
    case MessageType::leader_query:
      if (mine && st_.role == Role::leader) {
        Message reply = make(MessageType::leader_reply, id, sender);
        reply.leader = self();
        send(std::move(reply));
      } else if (!mine && m.leader == self() && adopt_from_leader_query(m)) {
        Message reply = make(MessageType::leader_reply, id, sender);
        reply.leader = self();
        send(std::move(reply));
      } else if (robust(ro().leader_liveness) && !mine && m.leader == self()) {
        send(make(MessageType::coalition_cancel, id, sender));  // "no": stop waiting for me
      }
      return;
    case MessageType::leader_reply:
      if (mine && st_.role == Role::member && sender == st_.leader) {
        leader_heard_this_step_ = true;
        st_.last_leader_contact_step = step_;
      }
      return;
    case MessageType::join_request:
      if (mine && st_.role == Role::leader) {
        add_member(sender, m.cost);
        Message accept = make(MessageType::join_accept, id, sender);
        accept.leader = self();
        accept.members = st_.coalition;
        send(std::move(accept));
      }
      return;
    case MessageType::join_accept:
      if (!mine && st_.join_task == id && st_.join_leader == sender && !executing_role() &&
          !completed(id) && can_do(id)) {
        become_member(id, sender, m.members);
      }
      return;
    case MessageType::release:
      if (m.receiver == kBroadcast && m.leader != kNone && m.leader != sender) {
        on_handover(m);
      } else if (mine && st_.role == Role::member && sender == st_.leader) {
        drop_role();
        set_status(id, TaskStatus::under_execution, sender);
        belief(id).max_cost = 0.0;
        belief(id).left_step = step_;
      }
      return;
    case MessageType::coalition_cancel: {
      infer_hard_deps(id);
      const TaskBelief& b = belief(id);
      if (b.status == TaskStatus::under_execution && b.holder == sender) {
        set_status(id, TaskStatus::free, kNone);
      }
      if (mine && st_.role == Role::member && sender == st_.leader) {
        drop_role();
        set_status(id, TaskStatus::free, kNone);
        belief(id).left_step = step_;
      }
      robot(sender).executing = kNone;
      return;
    }
    default:
      return;
  }
}

}  // namespace cobuild::coord::detail
