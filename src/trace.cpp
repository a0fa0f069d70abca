#include "cobuild/sim/trace.hpp"

#include <cstdio>

namespace cobuild::sim {

void TraceHasher::add_message(const coord::Message& m) {
  add(static_cast<std::uint64_t>(m.type));
  add_int(m.sender);
  add_int(m.receiver);
  add_int(m.task);
  add_int(m.step);
  add_int(m.auction_id);
  add_int(m.deadline_step);
  add_int(m.robot_models);
  add_length(m.cost);
  add_int(m.leader);
  add(m.members.size());
  for (coord::RobotId member : m.members)
    add_int(member);
  add(static_cast<std::uint64_t>(m.status));
  add_int(m.seq);
  add(m.has_object ? 1u : 0u);
  if (m.has_object) {
    add_length(m.object.x);
    add_length(m.object.y);
  }
  // Formations and re-grip requests only where a body uses them (box2d), so traces without
  // them hash as before.
  if (m.formation.revision != 0) {
    add(m.formation.revision);
    add_int(m.formation.face);
    add(m.formation.lanes.size());
    for (int lane : m.formation.lanes)
      add_int(lane);
    add(m.formation.regrip);
    add_int(m.formation.block);
    add(m.formation.route.size());
    for (const coord::Vec2& point : m.formation.route) {
      add_length(point.x);
      add_length(point.y);
    }
  }
  if (m.regrip) add(1u);
  // Of the body's status, what coordination counts (the rest, and the pose, it only carries).
  if (m.body.in_place || m.body.pressing)
    add((m.body.in_place ? 2u : 0u) + (m.body.pressing ? 4u : 0u));
  // Batched queries and replies (robust batch_queries) only where they are sent, so traces
  // without them hash as before.
  if (!m.queried.empty()) {
    add(m.queried.size());
    for (coord::TaskId id : m.queried)
      add_int(id);
  }
  if (!m.answers.empty()) {
    add(m.answers.size());
    for (const coord::StatusAnswer& a : m.answers) {
      add_int(a.task);
      add(static_cast<std::uint64_t>(a.status));
      add_int(a.leader);
      add(a.has_object ? 1u : 0u);
      if (a.has_object) {
        add_length(a.object.x);
        add_length(a.object.y);
      }
    }
  }
}

void TraceHasher::add_command(const coord::Command& c) {
  add_int(c.task);
  add(static_cast<std::uint64_t>(c.role));
  add(c.push_enabled ? 1u : 0u);
  add_int(c.coalition_size);
  add_int(c.coalition_rank);
  add(c.known_objects.size());
  for (const coord::ObjectSighting& object : c.known_objects) {
    add_int(object.object);
    add_length(object.position.x);
    add_length(object.position.y);
  }
}

std::string describe_message(const coord::Message& m) {
  std::string out(coord::message_type_name(m.type));
  out += ' ' + std::to_string(m.sender) + "->";
  out += m.receiver == coord::kBroadcast ? std::string("all") : std::to_string(m.receiver);
  if (m.task != coord::kNone) out += " task " + std::to_string(m.task);
  char buffer[64];
  switch (m.type) {
    case coord::MessageType::auction:
      out += " id " + std::to_string(m.auction_id) + " deadline " +
             std::to_string(m.deadline_step) + " models " + std::to_string(m.robot_models);
      break;
    case coord::MessageType::bid:
    case coord::MessageType::execution:
    case coord::MessageType::max_cost:
    case coord::MessageType::join_request:
      std::snprintf(buffer, sizeof buffer, " cost %.3f", m.cost);
      out += buffer;
      break;
    case coord::MessageType::warning:
    case coord::MessageType::status_reply:
      out += " status ";
      out += coord::task_status_name(m.status);
      break;
    default:
      break;
  }
  if (m.leader != coord::kNone) out += " leader " + std::to_string(m.leader);
  if (!m.members.empty()) {
    out += " members";
    for (coord::RobotId member : m.members)
      out += ' ' + std::to_string(member);
  }
  if (m.has_object) {
    std::snprintf(buffer, sizeof buffer, " object (%.2f, %.2f)", m.object.x, m.object.y);
    out += buffer;
  }
  if (!m.queried.empty()) {
    out += " tasks";
    for (coord::TaskId id : m.queried)
      out += ' ' + std::to_string(id);
  }
  for (std::size_t i = 0; i < m.answers.size(); ++i) {
    const coord::StatusAnswer& a = m.answers[i];
    out += (i == 0 ? " answers " : ", ") + std::to_string(a.task) + ' ';
    out += coord::task_status_name(a.status);
    if (a.leader != coord::kNone) out += " leader " + std::to_string(a.leader);
  }
  return out;
}

std::string hex64(std::uint64_t value) {
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(value));
  return buffer;
}

}  // namespace cobuild::sim
