#include "keep_clear.hpp"

#include <algorithm>
#include <cmath>

namespace cobuild::physics::box2d::control {
namespace {

constexpr double kCornerMargin = 0.5;  // m beyond the keep-out margin: where the robot goes
constexpr double kExitReached = 0.3;   // m

// The free corner nearest `p` of `site` grown by the keep-out margin, if any.
std::optional<Vec2> site_exit(const SiteSpec& site, const GridMap& known_map, Vec2 p,
                              double keep_out) {
  const Rect& area = site.area;
  const double gx = area.half_extent.x + keep_out + kCornerMargin;
  const double gy = area.half_extent.y + keep_out + kCornerMargin;
  std::optional<Vec2> exit;
  double best = 0.0;
  for (Vec2 corner : {Vec2{gx, gy}, Vec2{gx, -gy}, Vec2{-gx, gy}, Vec2{-gx, -gy}}) {
    if (site.angle != 0.0) corner = rotate(corner, site.angle);
    corner = Vec2{area.center.x + corner.x, area.center.y + corner.y};
    if (!known_map.free_at(corner)) continue;
    const double d = std::hypot(corner.x - p.x, corner.y - p.y);
    if (!exit || d < best) {
      best = d;
      exit = corner;
    }
  }
  return exit;
}

}  // namespace

DriveCommand keep_clear(Navigation& nav, NavigationSelf& self, ControlPort& port,
                        const WorldModel& model, const GridMap& known_map, double time) {
  const BehaviourParams& params = model.behaviour;
  const KeepClearParams& keep = params.keep_clear;
  const Vec2 p{self.pose.x, self.pose.y};
  const auto site = std::find_if(model.sites.begin(), model.sites.end(), [&](const SiteSpec& s) {
    return site_contains(s, p, keep.site_keep_out);
  });
  if (site != model.sites.end()) {
    if (const auto exit = site_exit(*site, known_map, p, keep.site_keep_out)) {
      DriveCommand out;
      if (!navigate(nav, self, port, params, time, *exit, kExitReached, {}, out)) return out;
    }
  }
  if (time >= self.next_sonar) {
    self.next_sonar = time + keep.sonar_period;
    self.sonar = port.fire_sonar_ring();
  }
  return away_from_echoes(self.sonar, self.kind, params);
}

}  // namespace cobuild::physics::box2d::control
