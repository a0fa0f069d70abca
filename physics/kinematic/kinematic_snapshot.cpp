// What the kinematic world looks like at an instant, for recording: the snapshot of its bodies
// and blocks, and the linear interpolation between two (sub-step samples for video).
#include <utility>

#include "kinematic/kinematic_body.hpp"

namespace cobuild::physics::kinematic {

WorldSnapshot snapshot_of(double time, const std::vector<Body>& bodies,
                          const std::vector<Block>& blocks, const coord::Mission& mission,
                          const std::vector<bool>& find_done) {
  WorldSnapshot snap;
  snap.time = time;
  snap.robots.resize(bodies.size());
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    const Body& body = bodies[i];
    RobotSnapshot& robot = snap.robots[i];
    robot.id = static_cast<RobotId>(i);
    robot.pose = body.pose;
    robot.alive = body.alive;
    robot.task = body.task;
    robot.task_state = body.state;
  }
  snap.blocks.resize(blocks.size());
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    BlockSnapshot& block = snap.blocks[i];
    block.id = static_cast<ObjectId>(i);
    block.pose = {blocks[i].position.x, blocks[i].position.y, blocks[i].angle};
    block.placed = blocks[i].placed;
  }
  // A block is found once a find task of it is done.
  for (const coord::Task& task : mission.tasks) {
    if (task.kind == coord::TaskKind::find && find_done[task.id])
      snap.blocks[task.object].found = true;
  }
  return snap;
}

WorldSnapshot interpolate(const WorldSnapshot& a, const WorldSnapshot& b, double alpha,
                          double time) {
  WorldSnapshot out = b;
  out.time = time;
  auto mix = [alpha](Pose2 p, Pose2 q) {
    return Pose2{p.x + (q.x - p.x) * alpha, p.y + (q.y - p.y) * alpha, q.theta};
  };
  for (std::size_t i = 0; i < out.robots.size() && i < a.robots.size(); ++i) {
    out.robots[i].pose = mix(a.robots[i].pose, b.robots[i].pose);
  }
  for (std::size_t i = 0; i < out.blocks.size() && i < a.blocks.size(); ++i) {
    out.blocks[i].pose = mix(a.blocks[i].pose, b.blocks[i].pose);
  }
  return out;
}

}  // namespace cobuild::physics::kinematic
