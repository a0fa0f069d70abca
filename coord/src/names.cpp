// Readable names of coord's enums, used in scene files, traces, CSVs and frames.
#include <array>
#include <bit>

#include "cobuild/coord/agent.hpp"
#include "cobuild/coord/body.hpp"
#include "cobuild/coord/message.hpp"
#include "cobuild/coord/mission.hpp"
#include "cobuild/coord/types.hpp"

namespace cobuild::coord {

std::vector<std::string> paper_capability_names() {
  return {kPaperCapabilityNames.begin(), kPaperCapabilityNames.end()};
}

int CapabilitySet::size() const {
  int n = std::popcount(low_);
  for (const std::uint64_t w : high_)
    n += std::popcount(w);
  return n;
}

int CapabilitySet::end_index() const {
  if (!high_.empty()) {
    return static_cast<int>(high_.size() + 1) * kWordBits - std::countl_zero(high_.back());
  }
  return kWordBits - std::countl_zero(low_);
}

std::vector<Capability> CapabilitySet::members() const {
  std::vector<Capability> out;
  const int end = end_index();
  for (int i = 0; i < end; ++i) {
    if (has(Capability(i))) out.push_back(Capability(i));
  }
  return out;
}

std::optional<Capability> find_capability(std::span<const std::string> names,
                                          std::string_view name) {
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return Capability(static_cast<int>(i));
  }
  return std::nullopt;
}

std::string capability_list(const CapabilitySet& set, std::span<const std::string> names) {
  std::string out;
  for (const Capability c : set.members()) {
    if (!out.empty()) out += ',';
    if (static_cast<std::size_t>(c.index) < names.size()) {
      out += names[static_cast<std::size_t>(c.index)];
    } else {
      out += '#';
      out += std::to_string(c.index);
    }
  }
  return out;
}

std::string_view task_kind_name(TaskKind kind) {
  return kind == TaskKind::find ? "find" : "push";
}

std::string_view message_type_name(MessageType type) {
  static constexpr std::array<std::string_view, kMessageTypeCount> names = {
      "auction",          "bid",       "auction_cancel", "offer",       "accept",
      "warning",          "execution", "sync",           "leave",       "leader_query",
      "leader_reply",     "max_cost",  "join_request",   "join_accept", "release",
      "coalition_cancel", "completed", "query",          "status_reply"};
  return names[static_cast<std::size_t>(type)];
}

std::string_view task_status_name(TaskStatus status) {
  static constexpr std::array<std::string_view, kTaskStatusCount> names = {
      "free", "under_auction", "under_execution", "completed"};
  return names[static_cast<std::size_t>(status)];
}

std::string_view body_task_state_name(BodyTaskState state) {
  static constexpr std::array<std::string_view, 7> names = {
      "idle", "travelling", "searching", "ready", "pushing", "done", "stuck"};
  return names[static_cast<std::size_t>(state)];
}

std::string_view role_name(Role role) {
  static constexpr std::array<std::string_view, 4> names = {"idle", "auctioneer", "leader",
                                                            "member"};
  return names[static_cast<std::size_t>(role)];
}

std::string_view protocol_variant_name(ProtocolVariant variant) {
  return variant == ProtocolVariant::paper ? "paper" : "robust";
}

}  // namespace cobuild::coord
