#pragma once
// Where a coalition of pushers stands behind the face of a block it pushes. Side by side when
// every robot then meets the face; on a face too narrow for that (three robots on a C's 0.8 m
// short face), in staggered rows: as many side by side as meet the face, and behind them, in the
// notches between two robots, pushers that push the row ahead (a robot in a notch presses on both
// of its neighbours, their sideways shares cancel). One robot per row is a column.
#include <vector>

#include "cobuild/physics/behaviour_params.hpp"

namespace cobuild::physics::box2d::control {

struct FormationPlace {
  double along = 0.0;  // m along the face from its middle
  double depth = 0.0;  // m further out from the face than the front row
  int row = 0;         // 0: the front row, at the face
};

// The largest number of robots of `radius` side by side (formation.lane_gap apart) whose centres
// all lie within `half_width` of the face's middle; at least 1.
int abreast_on_face(double half_width, double radius, const FormationParams& formation);

// The places of `size` pushers, in lane order: the front row left to right (along the face's
// direction), then each row behind it. Side by side when all `size` fit abreast.
std::vector<FormationPlace> formation_places(int size, double half_width, double radius,
                                             const FormationParams& formation);

}  // namespace cobuild::physics::box2d::control
