#pragma once
// Pieces of scene-file text shared by the scene generators (torture missions, cobuild generate).
#include <charconv>
#include <cstdio>
#include <string>
#include <vector>

namespace cobuild::sim::scene_text {

// A number as a scene file writes it: three decimals.
inline std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f", value);
  return text;
}

// A number as given, exactly: the shortest text that reads back as `value` (always with a
// decimal point or an exponent, so TOML reads a float).
inline std::string exact(double value) {
  char text[64];
  const auto end = std::to_chars(text, text + sizeof text, value).ptr;
  std::string out(text, end);
  if (out.find_first_of(".en") == std::string::npos) out += ".0";
  return out;
}

inline std::string id_list(const std::vector<int>& ids) {
  std::string out = "[";
  for (std::size_t i = 0; i < ids.size(); ++i)
    out += (i ? ", " : "") + std::to_string(ids[i]);
  return out + "]";
}

// The construction scene's block kinds A, B and C (1, 2 and 3 robots).
inline std::string paper_block_kinds() {
  return "[block_kind.A]\nhalf_extent = [0.3, 0.3]\nmass = 5.0\nfriction = 0.5\nrobots_needed = "
         "1\n\n"
         "[block_kind.B]\nhalf_extent = [0.4, 0.4]\nmass = 15.0\nfriction = 0.5\n"
         "robots_needed = 2\n\n"
         "[block_kind.C]\nhalf_extent = [0.4, 0.8]\nmass = 25.0\nfriction = 0.5\n"
         "robots_needed = 3\n\n";
}

}  // namespace cobuild::sim::scene_text
