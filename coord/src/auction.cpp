// Auction negotiation (III.E): the auctioneer announces, every valid receiver bids, the auctioneer
// bids too; at the deadline it cancels when it has fewer bids than the task's required robots,
// else ranks the bids, makes the cheapest the coalition leader and the next ones its members,
// skipping robots seen executing another task since. Concurrent auctions of one task: the
// auctioneer with more robot models wins, then the one with the smaller id.
#include <algorithm>

#include "agent_internal.hpp"

namespace cobuild::coord::detail {

void Agent::start_auction(TaskId id) {
  st_.role = Role::auctioneer;
  st_.role_task = id;
  Auction& a = st_.auction;
  a = Auction{};
  a.task = id;
  a.auction_id = ++st_.auction_counter;
  a.start_step = step_;
  a.deadline_step = step_ + to_.auction_duration;
  a.bids.push_back({self(), cost_for(id), step_});
  set_status(id, TaskStatus::under_auction, self());
  announce_auction();
}

void Agent::announce_auction() {
  Auction& a = st_.auction;
  a.robot_models = robot_models();
  belief(a.task).holder_models = a.robot_models;
  Message m = make(MessageType::auction, a.task);
  m.auction_id = a.auction_id;
  m.deadline_step = a.deadline_step;
  m.robot_models = a.robot_models;
  attach_object(m, a.task);
  send(std::move(m));
}

void Agent::on_auction(const Message& m) {
  const TaskId id = m.task;
  infer_hard_deps(id);
  // "The world knowledge is updated as the robot is not executing a task": an auctioneer holds
  // no executor role.
  robot(m.sender).executing = kNone;
  // Precaution (auction validity): warn an auctioneer whose model is behind.
  const TaskBelief& b = belief(id);
  if (b.status == TaskStatus::completed) {
    Message warning = make(MessageType::warning, id, m.sender);
    warning.status = TaskStatus::completed;
    attach_object(warning, id);
    send(std::move(warning));
    return;
  }
  if (executing_role() && st_.role_task == id) {
    Message warning = make(MessageType::warning, id, m.sender);
    warning.status = TaskStatus::under_execution;
    warning.leader = st_.leader;
    warning.evidence_step = step_;
    send(std::move(warning));
    return;
  }
  // Evidence older than the execution timeout is no basis for a warning: it would keep a
  // stale execution alive by bouncing between robots.
  const bool fresh =
      !robust(ro().stale_evidence_filter) || step_ - b.since_step <= to_.execution_timeout;
  if (b.status == TaskStatus::under_execution && b.holder != kNone && b.holder != m.sender &&
      fresh) {
    Message warning = make(MessageType::warning, id, m.sender);
    warning.status = TaskStatus::under_execution;
    warning.leader = b.holder;
    warning.evidence_step = b.since_step;
    send(std::move(warning));
    return;
  }
  // Concurrent auctions of one task: the auctioneer that announced more robot models wins, then
  // the smaller id. Receivers keep the winner as the auction's holder (and bid to both).
  const auto wins = [](int models_a, RobotId a, int models_b, RobotId robot_b) {
    return models_a > models_b || (models_a == models_b && a < robot_b);
  };
  if (st_.role == Role::auctioneer && st_.auction.task == id) {
    if (st_.auction.offering) return;
    if (!wins(m.robot_models, m.sender, st_.auction.robot_models, self())) return;
    cancel_auction(true);
  }
  if (b.status == TaskStatus::under_auction && b.holder != kNone && b.holder != m.sender &&
      wins(b.holder_models, b.holder, m.robot_models, m.sender)) {
    belief(id).since_step = step_;
  } else {
    set_status(id, TaskStatus::under_auction, m.sender);
    belief(id).holder_models = m.robot_models;
  }
  if (!can_do(id)) return;
  if (robust(ro().resolve_contention) && st_.role == Role::auctioneer && st_.auction.task != id &&
      !st_.auction.offering && task(st_.auction.task).required_robots > 1 &&
      wins(m.robot_models, m.sender, st_.auction.robot_models, self())) {
    cancel_auction(true);
    back_off();
  }
  if (executing_role() && robust(ro().busy_no_bid)) return;
  OpenBid* open = nullptr;
  for (OpenBid& o : st_.open_bids) {
    if (o.task == id && o.auctioneer == m.sender) open = &o;
  }
  if (open == nullptr) {
    st_.open_bids.push_back({id, m.sender, m.auction_id, m.deadline_step, -1000});
    open = &st_.open_bids.back();
  }
  open->auction_id = m.auction_id;
  open->deadline_step = m.deadline_step;
  if (open->last_sent_step == step_) return;
  open->last_sent_step = step_;
  send_bid(id, m.sender, m.auction_id);
}

void Agent::send_bid(TaskId id, RobotId auctioneer, int auction_id) {
  Message bid = make(MessageType::bid, id, auctioneer);
  bid.auction_id = auction_id;
  bid.cost = cost_for(id);
  send(std::move(bid));
}

// Robust repeat_auction: a bid is re-sent every step until the auction's deadline.
void Agent::resend_open_bids() {
  for (OpenBid& o : st_.open_bids) {
    if (o.last_sent_step == step_ || !bid_open(o, step_) || !can_do(o.task)) continue;
    o.last_sent_step = step_;
    send_bid(o.task, o.auctioneer, o.auction_id);
  }
}

// A bid is open until its auction's deadline; robust repeat_auction: past it too while the robot
// still believes the auction open, since an auction short of bids is extended and the bidder may
// have lost every announcement of the new deadline.
bool Agent::bid_open(const OpenBid& o, int step) const {
  if (step < o.deadline_step) return true;
  const TaskBelief& b = belief(o.task);
  return robust(ro().repeat_auction) && b.status == TaskStatus::under_auction &&
         b.holder == o.auctioneer;
}

void Agent::on_bid(const Message& m) {
  Auction& a = st_.auction;
  if (st_.role != Role::auctioneer || a.task != m.task || a.auction_id != m.auction_id ||
      a.offering) {
    return;
  }
  for (Bid& bid : a.bids) {
    if (bid.bidder == m.sender) {
      bid.cost = m.cost;
      bid.step = m.step;
      return;
    }
  }
  a.bids.push_back({m.sender, m.cost, m.step});
}

void Agent::on_auction_cancel(const Message& m) {
  infer_hard_deps(m.task);
  const TaskBelief& b = belief(m.task);
  if (b.status == TaskStatus::under_auction && b.holder == m.sender) {
    set_status(m.task, TaskStatus::free, kNone);
  }
  std::erase_if(st_.open_bids,
                [&](const OpenBid& o) { return o.task == m.task && o.auctioneer == m.sender; });
}

void Agent::on_offer(const Message& m) {
  const TaskId id = m.task;
  infer_hard_deps(id);
  if (completed(id)) return;
  std::erase_if(st_.open_bids,
                [&](const OpenBid& o) { return o.task == id && o.auctioneer == m.sender; });
  // Another auction of this task has formed its coalition: ours would only run in parallel.
  if (st_.role == Role::auctioneer && st_.auction.task == id && !st_.auction.offering) {
    cancel_auction(true);
  }
  if (!(executing_role() && st_.role_task == id)) {
    set_status(id, TaskStatus::under_execution, m.leader);
  }
  if (std::find(m.members.begin(), m.members.end(), self()) == m.members.end()) return;
  std::erase_if(st_.pending_offers, [id](const Message& o) { return o.task == id; });
  Message offer = m;
  offer.step = step_;  // when it became a confirmed task for this robot
  st_.pending_offers.push_back(std::move(offer));
}

bool Agent::recently_executing_other(RobotId robot_id, TaskId id) const {
  const RobotBelief& r = st_.robots[static_cast<std::size_t>(robot_id)];
  return r.executing != kNone && r.executing != id && !completed(r.executing) &&
         step_ - r.executing_step <= model_.params.recently_executing;
}

void Agent::auction_duties() {
  Auction& a = st_.auction;
  if (a.offering) {
    // Robust repeat_offers: re-send until the leader is heard executing the task. A leader never
    // heard has declined (it took another offer) or is gone: the next bidders get the offer.
    if (leader_heard_this_step_) {
      cancel_auction(false);
      return;
    }
    if (step_ - a.offer_step >= std::max(ro().offer_timeout, to_.member_timeout)) {
      const RobotId silent = a.offered_leader;
      std::erase_if(a.bids, [silent](const Bid& bid) { return bid.bidder == silent; });
      a.offering = false;
      a.offered.clear();
      a.offered_leader = kNone;
      set_status(a.task, TaskStatus::under_auction, self());
      finish_auction();
      return;
    }
    Message offer = make(MessageType::offer, a.task);
    offer.auction_id = a.auction_id;
    offer.leader = a.offered_leader;
    offer.members = a.offered;
    attach_object(offer, a.task);
    send(std::move(offer));
    return;
  }
  if (step_ < a.deadline_step) {
    if (robust(ro().repeat_auction) && step_ > a.start_step) announce_auction();
    return;
  }
  finish_auction();
}

void Agent::finish_auction() {
  Auction& a = st_.auction;
  const TaskId id = a.task;
  for (Bid& bid : a.bids) {
    if (bid.bidder == self()) {
      bid.cost = cost_for(id);
      bid.step = step_;
    }
  }
  std::vector<Bid> eligible;
  eligible.reserve(a.bids.size());
  for (const Bid& bid : a.bids) {
    if (bid.bidder == self() || !recently_executing_other(bid.bidder, id)) {
      eligible.push_back(bid);
    }
  }
  const auto required = static_cast<std::size_t>(std::max(1, task(id).required_robots));
  if (eligible.size() < required) {
    if (robust(ro().repeat_auction) && a.extensions < ro().auction_extensions) {
      ++a.extensions;
      a.deadline_step = step_ + to_.auction_duration;
      announce_auction();
      return;
    }
    cancel_auction(true);
    back_off();
    return;
  }
  std::sort(eligible.begin(), eligible.end(), [](const Bid& x, const Bid& y) {
    return x.cost != y.cost ? x.cost < y.cost : x.bidder < y.bidder;
  });
  std::vector<RobotId> chosen;
  chosen.reserve(required);
  for (std::size_t i = 0; i < required; ++i)
    chosen.push_back(eligible[i].bidder);
  const RobotId leader = chosen.front();
  Message offer = make(MessageType::offer, id);
  offer.auction_id = a.auction_id;
  offer.leader = leader;
  offer.members = chosen;
  attach_object(offer, id);
  send(std::move(offer));
  set_status(id, TaskStatus::under_execution, leader);
  const bool selected = std::find(chosen.begin(), chosen.end(), self()) != chosen.end();
  if (selected || !robust(ro().repeat_offers)) {
    st_.role = Role::idle;
    st_.role_task = kNone;
    st_.auction = Auction{};
    if (leader == self()) {
      become_leader(id, chosen);
    } else if (selected) {
      become_member(id, leader, chosen);
    }
    return;
  }
  a.offering = true;
  a.offer_step = step_;
  a.offered_leader = leader;
  a.offered = std::move(chosen);
}

void Agent::cancel_auction(bool broadcast) {
  const TaskId id = st_.auction.task;
  if (id != kNone) {
    if (broadcast) send(make(MessageType::auction_cancel, id));
    const TaskBelief& b = belief(id);
    if (b.status == TaskStatus::under_auction && b.holder == self()) {
      set_status(id, TaskStatus::free, kNone);
    }
  }
  st_.auction = Auction{};
  if (st_.role == Role::auctioneer) {
    st_.role = Role::idle;
    st_.role_task = kNone;
  }
}

// Robots that start auctions in the same step can pick each other for their coalitions forever;
// a random wait before the next auction breaks the symmetry (robust resolve_contention).
void Agent::back_off() {
  if (!robust(ro().resolve_contention)) {
    st_.auction_ready_step = step_ + 1;
    return;
  }
  const auto jitter = static_cast<std::uint64_t>(std::max(0, model_.params.auction_retry_jitter));
  st_.auction_ready_step = step_ + 1 + static_cast<int>(st_.rng.below(jitter + 1));
}

}  // namespace cobuild::coord::detail
