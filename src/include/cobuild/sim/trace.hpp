#pragma once
// The run's trace: readable event lines and a 64-bit FNV-1a-style hash over a canonical byte stream
// of every step (messages, receptions, commands, quantised poses). The hash depends only on what
// happened, never on thread count, timing or rendering.
#include <cmath>
#include <cstdint>
#include <string>

#include "cobuild/coord/body.hpp"
#include "cobuild/coord/message.hpp"

namespace cobuild::sim {

class TraceHasher {
 public:
  // FNV-1a over 64-bit words (one multiply per word instead of eight), with a final xor-shift
  // per word so high input bits reach the low bits of the state.
  void add(std::uint64_t value) {
    hash_ ^= value;
    hash_ *= 0x100000001B3ull;
    hash_ ^= hash_ >> 29;
  }
  void add_int(long long value) { add(static_cast<std::uint64_t>(value)); }
  // Quantised so the hash names the trajectory, not the last bits of its arithmetic.
  void add_length(double metres) { add_int(round_half_away(metres * 1e4)); }
  void add_message(const coord::Message& message);
  void add_command(const coord::Command& command);
  std::uint64_t value() const { return hash_; }
  // std::llround without its library call, where the rounding is exact (below 2^52); beyond,
  // and for NaN, std::llround itself.
  static long long round_half_away(double x) {
    constexpr double kExact = 4503599627370496.0;  // 2^52
    if (!(std::abs(x) < kExact)) return std::llround(x);
    const auto whole = static_cast<long long>(x);            // toward zero
    const double fraction = x - static_cast<double>(whole);  // exact below 2^52
    if (fraction >= 0.5) return whole + 1;
    if (fraction <= -0.5) return whole - 1;
    return whole;
  }

 private:
  std::uint64_t hash_ = 0xCBF29CE484222325ull;
};

// "auction 3->all task 5 id 2 deadline 14 models 9", for trace files.
std::string describe_message(const coord::Message& message);

std::string hex64(std::uint64_t value);

}  // namespace cobuild::sim
