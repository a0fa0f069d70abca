#pragma once
// Basic identifiers and plain geometry shared by every cobuild module.
#include <array>
#include <compare>
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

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
  friend bool operator==(const Vec2&, const Vec2&) = default;
};

struct Pose2 {
  double x = 0.0;      // m
  double y = 0.0;      // m
  double theta = 0.0;  // rad, counter-clockwise from +x
  friend bool operator==(const Pose2&, const Pose2&) = default;
};

// Capabilities are names a mission declares (Mission::capability_names; a scene's top-level
// `capabilities = [...]`). A Capability is the position of its name in that list; a CapabilitySet
// is a set of positions of any size. coord gives no name a meaning: whether a robot may do a task
// is only `robot caps covers task caps`.
struct Capability {
  int index;  // position in the mission's capability_names, >= 0

  explicit constexpr Capability(int i) : index(i) {}
  friend constexpr bool operator==(Capability, Capability) = default;
  friend constexpr auto operator<=>(Capability, Capability) = default;

  // The paper's four (Table 1's capabilities 0-3) at their positions in the declaration a mission
  // has when it declares none (kPaperCapabilityNames). For code that builds the paper's mission
  // in C++ (tests); the backends and the renderer resolve capabilities by name.
  static const Capability blob_finder;
  static const Capability sonar;
  static const Capability prod_ac;
  static const Capability prod_b;
};
inline constexpr Capability Capability::blob_finder{0};
inline constexpr Capability Capability::sonar{1};
inline constexpr Capability Capability::prod_ac{2};
inline constexpr Capability Capability::prod_b{3};

// The declaration a mission (and a scene file) without one has: the paper's Table 1 names.
inline constexpr std::array<std::string_view, 4> kPaperCapabilityNames = {"blob_finder", "sonar",
                                                                          "prod_ac", "prod_b"};
std::vector<std::string> paper_capability_names();

// A set of capabilities, any number of them: a bitset over capability indices whose first 64 bits
// live inline (no allocation for scenes of up to 64 capabilities), the rest in a vector that
// never ends in a zero word, so equal sets compare equal whatever their history.
class CapabilitySet {
 public:
  CapabilitySet() = default;
  CapabilitySet(std::initializer_list<Capability> capabilities) {
    for (const Capability c : capabilities)
      add(c);
  }

  // Throws std::out_of_range for a negative index.
  void add(Capability c) {
    if (c.index < 0) throw std::out_of_range("CapabilitySet::add: negative capability index");
    std::uint64_t& w = word_for_writing(c.index);
    w |= bit(c.index);
  }
  void remove(Capability c) {
    if (!has(c)) return;
    if (c.index < kWordBits) {
      low_ &= ~bit(c.index);
      return;
    }
    high_[static_cast<std::size_t>(c.index / kWordBits - 1)] &= ~bit(c.index);
    while (!high_.empty() && high_.back() == 0)
      high_.pop_back();
  }
  bool has(Capability c) const {
    if (c.index < 0) return false;
    if (c.index < kWordBits) return (low_ & bit(c.index)) != 0;
    const auto w = static_cast<std::size_t>(c.index / kWordBits - 1);
    return w < high_.size() && (high_[w] & bit(c.index)) != 0;
  }
  // True when every capability of `required` is in this set.
  bool covers(const CapabilitySet& required) const {
    if ((required.low_ & ~low_) != 0) return false;
    // `required`'s last word is non-zero: more words than ours means a capability we lack.
    if (required.high_.size() > high_.size()) return false;
    for (std::size_t i = 0; i < required.high_.size(); ++i) {
      if ((required.high_[i] & ~high_[i]) != 0) return false;
    }
    return true;
  }
  bool empty() const { return low_ == 0 && high_.empty(); }
  // Number of capabilities in the set.
  int size() const;
  // One past the largest index in the set; 0 for the empty set.
  int end_index() const;
  // The capabilities in index order.
  std::vector<Capability> members() const;

  friend bool operator==(const CapabilitySet&, const CapabilitySet&) = default;

 private:
  static constexpr int kWordBits = 64;
  static std::uint64_t bit(int index) { return std::uint64_t{1} << (index % kWordBits); }
  std::uint64_t& word_for_writing(int index) {
    if (index < kWordBits) return low_;
    const auto w = static_cast<std::size_t>(index / kWordBits - 1);
    if (w >= high_.size()) high_.resize(w + 1, 0);
    return high_[w];
  }

  std::uint64_t low_ = 0;            // capabilities 0..63
  std::vector<std::uint64_t> high_;  // capabilities 64.., 64 per word
};

// Position of `name` in `names` (a mission's capability_names), if it is there.
std::optional<Capability> find_capability(std::span<const std::string> names,
                                          std::string_view name);

// "blob_finder,sonar,prod_ac" in index order, with the names of `names`; an index without a name
// there prints as "#70".
std::string capability_list(const CapabilitySet& set, std::span<const std::string> names);

}  // namespace cobuild::coord
