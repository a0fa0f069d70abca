#pragma once
// One frame of a run, drawn from plain data only: the immutable world model, a snapshot of the
// world, and summaries of the agents, tasks and messages of the step. Never a live backend.
//
// What a frame shows (colours in palette.hpp):
// - HUD bar: scene / backend / seed, step, simulated time, loss, failures and crashes so far,
//   messages sent (delivered, lost), tasks physically done.
// - Arena floor, walls around it, obstacles; the construction site with one dashed box per slot
//   and the slot's construction order inside it.
// - Blocks in their kind's colour (A white, B gray, C black) with an outline that reads on the
//   floor, their name as label ('?' until found); a placed block gets a thick green outline.
// - Robots: body filled with the role colour (idle, auctioneer, leader, member), a heading nose,
//   a label "R<id> <caps>" (one character per declared capability: B blob_finder, S sonar,
//   a prod_ac, b prod_b, another name its first letter, - missing) and the role with its task
//   id ("lead T5"); a crashed robot is a near-black body under a red X and ring.
// - Sonar cones (translucent, to the measured range) with echo dots; the blob finder's field of
//   view wedge with lines to its detections (robots with the capability "blob_finder"). Coalition
//   links leader -> members (thick purple).
// - The step's deliveries as arrows sender -> receiver: solid green delivered, dashed red lost.
// - Task panel: per task its id, name, true state (chip colour) and how many live robots believe
//   it free / under auction / under execution / completed; legend below.
#include <array>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "cobuild/coord/agent.hpp"
#include "cobuild/coord/message.hpp"
#include "cobuild/coord/mission.hpp"
#include "cobuild/physics/backend.hpp"
#include "cobuild/physics/world_model.hpp"

namespace cobuild::render {

struct RobotView {
  coord::RobotId id = coord::kNone;
  bool alive = true;
  coord::CapabilitySet caps;
  coord::Role role = coord::Role::idle;
  coord::TaskId role_task = coord::kNone;  // task of the auctioneer / leader / member role
  coord::TaskId executing = coord::kNone;
  coord::RobotId leader = coord::kNone;
  std::vector<coord::RobotId> coalition;  // as leader: members including itself
};

struct TaskView {
  coord::TaskId id = coord::kNone;
  std::string name;
  // The true state: completed from the world's physics; otherwise what live robots actually do
  // (someone executes it, someone auctions it) or free.
  coord::TaskStatus truth = coord::TaskStatus::free;
  std::array<int, coord::kTaskStatusCount> believers{};  // live robots believing each status
  friend bool operator==(const TaskView&, const TaskView&) = default;
};

// One delivery attempt of one message to one receiver.
struct MessageView {
  coord::RobotId sender = coord::kNone;
  coord::RobotId receiver = coord::kNone;
  coord::MessageType type = coord::MessageType::query;
  bool delivered = false;  // false: lost on the radio
};

struct HudView {
  std::string title;  // scene and backend
  int step = 0;
  int max_steps = 0;
  double time = 0.0;  // s, simulated
  double loss = 0.0;  // probability of losing each message per receiver
  int failures = 0;   // crashes scheduled
  int crashed = 0;    // crashes so far
  long messages = 0;  // sent so far
  long delivered = 0;
  long lost = 0;
  int tasks_done = 0;
  int task_count = 0;
};

struct FrameInput {
  const physics::WorldModel* world = nullptr;  // required
  physics::WorldSnapshot snapshot;
  std::vector<RobotView> robots;  // id order, same length as snapshot.robots
  std::vector<TaskView> tasks;    // id order
  std::vector<MessageView> messages;
  HudView hud;
  // The mission's capability names (index order): robot labels, and which robots have a camera.
  std::vector<std::string> capability_names = coord::paper_capability_names();
};

struct DrawOptions {
  cv::Size size{1280, 720};  // px
  bool sonar = true;
  bool camera = true;
  bool messages = true;
  bool coalitions = true;
};

// Where things land in a frame: a HUD bar on top, the task panel on the right, the arena scaled
// to fit the rest with y pointing up.
struct FrameLayout {
  cv::Size size;
  cv::Rect hud;
  cv::Rect arena;  // the arena's pixels
  cv::Rect panel;
  double scale = 1.0;  // px per m
  cv::Point2d origin;  // px, where the world's (0, 0) lands
  cv::Point2d to_pixel(coord::Vec2 world) const;
  cv::Point2d to_pixel(double x, double y) const { return to_pixel(coord::Vec2{x, y}); }
};

FrameLayout frame_layout(const physics::WorldModel& world, cv::Size size);

// A robot's capabilities as its label reads them: one character per declared capability (`names`,
// the mission's, index order), its letter where the robot has it and '-' where not; the paper's
// four read B (blob_finder), S (sonar), a (prod_ac), b (prod_b), any other name its first
// character. Past kLabelCapabilities declared names, "+N" counts the robot's further ones.
inline constexpr std::size_t kLabelCapabilities = 8;
std::string capability_letters(const coord::CapabilitySet& caps,
                               std::span<const std::string> names);

// Throws std::invalid_argument on an input it cannot draw (no world, size too small, robot views
// not matching the snapshot).
cv::Mat draw_frame(const FrameInput& input, const DrawOptions& options);

// Draws frame after frame of one world, keeping the static layer (arena, walls, obstacles, site)
// so each frame only copies it, and the HUD and task panel drawn over it until they change.
// Produces exactly the pixels of draw_frame.
class FrameRenderer {
 public:
  explicit FrameRenderer(DrawOptions options) : options_(options) {}
  const cv::Mat& draw(const FrameInput& input);
  const DrawOptions& options() const { return options_; }

 private:
  void update_chrome(const FrameInput& input, const FrameLayout& layout);

  DrawOptions options_;
  const physics::WorldModel* static_world_ = nullptr;
  cv::Mat static_layer_;
  // The static layer with the HUD and task panel of the last frame, and what they show.
  cv::Mat chrome_;
  bool chrome_valid_ = false;
  std::optional<std::string> chrome_hud_;
  std::optional<std::vector<TaskView>> chrome_tasks_;
  cv::Mat frame_;
  cv::Mat sonar_mask_;  // scratch: where the sonar cones cover the frame
};

}  // namespace cobuild::render
