// Readable names of coord's enums, used in scene files, traces, CSVs and frames.
#include <array>

#include "cobuild/coord/agent.hpp"
#include "cobuild/coord/body.hpp"
#include "cobuild/coord/message.hpp"
#include "cobuild/coord/mission.hpp"
#include "cobuild/coord/types.hpp"

namespace cobuild::coord {
namespace {
constexpr std::array<std::string_view, kCapabilityCount> kCapabilityNames = {"blob_finder", "sonar",
                                                                             "prod_ac", "prod_b"};
}  // namespace

std::string_view capability_name(Capability capability) {
  return kCapabilityNames[static_cast<std::size_t>(capability)];
}

std::optional<Capability> capability_from_name(std::string_view name) {
  for (std::size_t i = 0; i < kCapabilityNames.size(); ++i) {
    if (kCapabilityNames[i] == name) return static_cast<Capability>(i);
  }
  return std::nullopt;
}

std::string capability_list(CapabilitySet set) {
  std::string out;
  for (int i = 0; i < kCapabilityCount; ++i) {
    const auto c = static_cast<Capability>(i);
    if (!set.has(c)) continue;
    if (!out.empty()) out += ',';
    out += capability_name(c);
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
