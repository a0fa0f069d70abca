#include "formation.hpp"

#include <algorithm>
#include <cmath>

namespace cobuild::physics::box2d::control {

int abreast_on_face(double half_width, double radius, const FormationParams& formation) {
  const double lane = 2.0 * radius + formation.lane_gap;
  // (n - 1) / 2 lanes either side of the middle, each centre on the face.
  return 1 + std::max(0, static_cast<int>(std::floor(2.0 * half_width / lane + 1e-9)));
}

std::vector<FormationPlace> formation_places(int size, double half_width, double radius,
                                             const FormationParams& formation) {
  const double lane = 2.0 * radius + formation.lane_gap;
  const int front = std::min(size, abreast_on_face(half_width, radius, formation));
  // A robot in a notch sits lane / 2 across from each neighbour ahead, its body row_gap clear of
  // theirs; one straight behind another (a column, or a row's odd one out) 2 radius + row_gap.
  const double spacing = 2.0 * radius + formation.row_gap;
  const double notch_depth = std::sqrt(std::max(0.0, spacing * spacing - 0.25 * lane * lane));
  std::vector<FormationPlace> places;
  double depth = 0.0;
  int previous = 0;
  for (int row = 0; static_cast<int>(places.size()) < size; ++row) {
    // Rows alternate between the front row's lanes and the notches between them; a row not
    // filled is centred (pushing off the middle would turn the block).
    const int room = row % 2 == 0 ? front : std::max(1, front - 1);
    const int count = std::min(room, size - static_cast<int>(places.size()));
    if (row > 0) depth += (count % 2 != previous % 2) ? notch_depth : spacing;
    for (int i = 0; i < count; ++i)
      places.push_back(FormationPlace{(i - (count - 1) / 2.0) * lane, depth, row});
    previous = count;
  }
  return places;
}

}  // namespace cobuild::physics::box2d::control
