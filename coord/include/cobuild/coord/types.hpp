#pragma once
// Basic identifiers and plain geometry shared by every cobuild module.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace cobuild::coord {

// Ids are dense: robots 0..n-1, tasks 0..m-1, objects 0..k-1 (the scene loader checks this),
// so per-id state lives in vectors iterated in id order.
using RobotId = int;
using TaskId = int;
using ObjectId = int;
inline constexpr int kNone = -1;
inline constexpr RobotId kBroadcast = -1;

struct Vec2 {
  double x = 0.0;  // m
  double y = 0.0;  // m
};

struct Pose2 {
  double x = 0.0;      // m
  double y = 0.0;      // m
  double theta = 0.0;  // rad, counter-clockwise from +x
};

// The paper's capabilities 0-3 (Table 1): blob finder, sonar, prod for A and C, prod for B.
enum class Capability : std::uint8_t { blob_finder = 0, sonar = 1, prod_ac = 2, prod_b = 3 };
inline constexpr int kCapabilityCount = 4;

std::string_view capability_name(Capability capability);
std::optional<Capability> capability_from_name(std::string_view name);

struct CapabilitySet {
  std::uint32_t bits = 0;

  void add(Capability c) { bits |= 1u << static_cast<unsigned>(c); }
  bool has(Capability c) const { return (bits >> static_cast<unsigned>(c)) & 1u; }
  // True when every capability of `required` is in this set.
  bool covers(CapabilitySet required) const { return (required.bits & ~bits) == 0; }
  friend bool operator==(CapabilitySet, CapabilitySet) = default;
};

// "blob_finder,sonar,prod_ac" in capability order.
std::string capability_list(CapabilitySet set);

}  // namespace cobuild::coord
