// The [box2d.behaviour] tables: the box2d robots' controller tuning (physics::BehaviourParams),
// one sub-table per controller ([box2d.behaviour.drive], .navigation, .keep_clear, .formation,
// .block_route, .push_pace, .perception). Omitted fields keep the defaults; the kinematic backend
// ignores them.
#include "scene_fields.hpp"

namespace cobuild::sim::scene_detail {

namespace {

using physics::BlockRouteParams;
using physics::DriveParams;
using physics::FormationParams;
using physics::KeepClearParams;
using physics::NavigationParams;
using physics::PerceptionParams;
using physics::PushPaceParams;

const Bounds kFraction = Bounds::open(0.0, 1.0);    // of the kind's top speed
const Bounds kLength = Bounds::closed(0.0, 100.0);  // m
const Bounds kPeriod = Bounds::closed(1e-3, 60.0);  // s
const Bounds kTime = Bounds::closed(0.0, 3600.0);   // s

const Field<DriveParams> kDriveFields[] = {
    {"heading_gain", &DriveParams::heading_gain, Bounds::closed(0.1, 100.0)},
    {"travel_speed", &DriveParams::travel_speed, kFraction},
};

const Field<NavigationParams> kNavigationFields[] = {
    {"waypoint_reach", &NavigationParams::waypoint_reach, kLength},
    {"avoid_range", &NavigationParams::avoid_range, Bounds::closed(0.01, 100.0)},
    {"avoid_near_goal", &NavigationParams::avoid_near_goal, kLength},
    {"front_sonar_period", &NavigationParams::front_sonar_period, kPeriod},
    {"jam_time", &NavigationParams::jam_time, kTime},
    {"jam_progress", &NavigationParams::jam_progress, kLength},
    {"backoff_time", &NavigationParams::backoff_time, kTime},
    {"backoff_speed", &NavigationParams::backoff_speed, kFraction},
    {"backoff_turn", &NavigationParams::backoff_turn, Bounds::closed(0.0, 100.0)},
    {"replan_goal_moved", &NavigationParams::replan_goal_moved, kLength},
};

const Field<KeepClearParams> kKeepClearFields[] = {
    {"range", &KeepClearParams::range, Bounds::closed(0.01, 100.0)},
    {"sonar_period", &KeepClearParams::sonar_period, kPeriod},
    {"site_keep_out", &KeepClearParams::site_keep_out, kLength},
    {"speed", &KeepClearParams::speed, kFraction},
    {"least_push", &KeepClearParams::least_push, Bounds::closed(0.0, 100.0)},
};

const Field<FormationParams> kFormationFields[] = {
    {"lane_gap", &FormationParams::lane_gap, Bounds::closed(0.0, 10.0)},
    {"row_gap", &FormationParams::row_gap, Bounds::closed(0.0, 10.0)},
    {"staggered_leg_cost", &FormationParams::staggered_leg_cost, kLength},
};

const Field<BlockRouteParams> kBlockRouteFields[] = {
    {"clearance", &BlockRouteParams::clearance, kLength},
    {"clearance_weight", &BlockRouteParams::clearance_weight, Bounds::closed(0.0, 1000.0)},
    {"turn_cost", &BlockRouteParams::turn_cost, kLength},
    {"retry_period", &BlockRouteParams::retry_period, kTime},
};

const Field<PushPaceParams> kPushPaceFields[] = {
    {"corner_floor", &PushPaceParams::corner_floor, Bounds::closed(0.0, 100.0)},
    {"corner_gain", &PushPaceParams::corner_gain, Bounds::closed(0.0, 100.0)},
};

const Field<PerceptionParams> kPerceptionFields[] = {
    {"block_memory", &PerceptionParams::block_memory, kTime},
    {"body_merge", &PerceptionParams::body_merge, kLength},
};

template <class Params>
void read_group(const Table& behaviour, std::string_view key, std::span<const Field<Params>> fields,
                Params& params) {
  const toml::table* raw = sub_table(behaviour, key);
  if (raw == nullptr) return;
  const Table group(behaviour.source(), *raw,
                    std::string(behaviour.path()) + "." + std::string(key),
                    field_keys<Params>(fields, {}));
  read_fields<Params>(group, fields, params);
}

}  // namespace

void read_behaviour(const Table& top, physics::BehaviourParams& params) {
  const toml::table* box2d_raw = sub_table(top, "box2d");
  if (box2d_raw == nullptr) return;
  const Table box2d(top.source(), *box2d_raw, "box2d", {"behaviour"});
  const toml::table* raw = sub_table(box2d, "behaviour");
  if (raw == nullptr) return;
  const Table behaviour(
      top.source(), *raw, "box2d.behaviour",
      {"drive", "navigation", "keep_clear", "formation", "block_route", "push_pace", "perception"});
  read_group<DriveParams>(behaviour, "drive", kDriveFields, params.drive);
  read_group<NavigationParams>(behaviour, "navigation", kNavigationFields, params.navigation);
  read_group<KeepClearParams>(behaviour, "keep_clear", kKeepClearFields, params.keep_clear);
  read_group<FormationParams>(behaviour, "formation", kFormationFields, params.formation);
  read_group<BlockRouteParams>(behaviour, "block_route", kBlockRouteFields, params.block_route);
  read_group<PushPaceParams>(behaviour, "push_pace", kPushPaceFields, params.push_pace);
  read_group<PerceptionParams>(behaviour, "perception", kPerceptionFields, params.perception);
}

}  // namespace cobuild::sim::scene_detail
