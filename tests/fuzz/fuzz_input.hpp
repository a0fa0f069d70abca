#pragma once
// Reads a fuzzer's bytes as small choices: once they run out every read gives its lowest value, so
// any input, however short, decodes to something.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace cobuild::fuzz {

class FuzzInput {
 public:
  FuzzInput(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  bool empty() const { return pos_ >= size_; }
  std::uint8_t byte() { return pos_ < size_ ? data_[pos_++] : 0; }
  bool flag() { return (byte() & 1u) != 0; }
  // In [0, n), n >= 1.
  int below(int n) { return static_cast<int>(byte() % static_cast<unsigned>(n)); }
  int in(int lo, int hi) { return lo + below(hi - lo + 1); }
  // A finite number in [0, scale], 65,536 levels.
  double fraction(double scale) {
    const unsigned high = byte();
    const unsigned low = byte();
    return scale * static_cast<double>((high << 8) | low) / 65535.0;
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

// The bytes as NUL-separated strings (a trailing piece without a NUL counts too).
inline std::vector<std::string> split_at_nul(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> parts(1);
  for (std::size_t i = 0; i < size; ++i) {
    if (data[i] == 0) {
      parts.emplace_back();
    } else {
      parts.back() += static_cast<char>(data[i]);
    }
  }
  if (parts.back().empty()) parts.pop_back();
  return parts;
}

}  // namespace cobuild::fuzz
