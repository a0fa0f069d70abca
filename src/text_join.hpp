#pragma once
// Small text helpers of the sweep outputs. append_joined grows a separated list in place
// ("a, b, c"); appending piece by piece also keeps GCC 12 from a -Wrestrict false positive that
// `list += (list.empty() ? "" : ", ") + item` trips.
#include <cstdio>
#include <string>
#include <string_view>

namespace cobuild::sim {

// "%.6g": 0.3, 1e-05, 100.
inline std::string format_general(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.6g", value);
  return buffer;
}

inline std::string format_fixed(double value, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, value);
  return buffer;
}

inline void append_joined(std::string& list, std::string_view separator, std::string_view item) {
  if (!list.empty()) list += separator;
  list += item;
}

}  // namespace cobuild::sim
