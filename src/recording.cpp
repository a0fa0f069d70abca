// The recording observer (render helper's file): turns each step's StepView and the sub-step
// snapshots of act() into render's plain-data FrameInput, draws frames at fixed simulated times,
// and writes the video, the PNG dump and the timeline. It only reads the run.
#include "cobuild/sim/render_recorder.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "cobuild/render/frame.hpp"
#include "cobuild/render/timeline.hpp"
#include "cobuild/render/video.hpp"

namespace cobuild::sim {

namespace {

constexpr double kMaxVideoSeconds = 60.0;  // s, a whole mission at the default speed fits in this
constexpr double kTimeEpsilon = 1e-9;      // s, frame times that land on a sample take it
constexpr int kMinWidth = kRecordMinWidth;
constexpr int kMinHeight = kRecordMinHeight;
constexpr int kMaxSide = kRecordMaxSide;
constexpr double kMaxFramesPerSimSecond = kRecordMaxFramesPerSimSecond;

// Into [-pi, pi] in O(1), whatever the size of `a`.
double wrap_angle(double a) {
  constexpr double kPi = 3.14159265358979323846;
  if (a >= -kPi && a <= kPi) return a;
  return std::remainder(a, 2.0 * kPi);
}

coord::Pose2 lerp_pose(const coord::Pose2& a, const coord::Pose2& b, double t) {
  return {a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t,
          a.theta + wrap_angle(b.theta - a.theta) * t};
}

// The world at simulated time `time` between two samples: poses interpolated, everything
// discrete (alive, sensors, placed) from the nearer sample.
physics::WorldSnapshot interpolate(const physics::WorldSnapshot& a, const physics::WorldSnapshot& b,
                                   double time) {
  const double span = b.time - a.time;
  const double t = span > 0.0 ? std::clamp((time - a.time) / span, 0.0, 1.0) : 1.0;
  physics::WorldSnapshot out = t < 0.5 ? a : b;
  out.time = time;
  if (a.robots.size() == b.robots.size()) {
    for (std::size_t i = 0; i < out.robots.size(); ++i) {
      out.robots[i].pose = lerp_pose(a.robots[i].pose, b.robots[i].pose, t);
    }
  }
  if (a.blocks.size() == b.blocks.size()) {
    for (std::size_t i = 0; i < out.blocks.size(); ++i) {
      out.blocks[i].pose = lerp_pose(a.blocks[i].pose, b.blocks[i].pose, t);
    }
  }
  return out;
}

// Outputs go where they are asked: missing folders above them are created (as --frames does).
void create_parent_dir(const std::string& what, const std::string& path) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  if (parent.empty()) return;
  std::error_code error;
  std::filesystem::create_directories(parent, error);
  if (error || !std::filesystem::is_directory(parent)) {
    throw std::runtime_error("recording: " + what + " " + path + ": cannot create directory " +
                             parent.string() + (error ? " (" + error.message() + ")" : ""));
  }
}

// Checks every option, then creates the folders the outputs go in.
void check_options(const RecordOptions& options) {
  auto fail = [](const std::string& what) { throw std::runtime_error("recording: " + what); };
  if (options.width < kMinWidth || options.width > kMaxSide || options.width % 2 != 0) {
    fail("width " + std::to_string(options.width) + " px: expected an even number in [" +
         std::to_string(kMinWidth) + ", " + std::to_string(kMaxSide) + "]");
  }
  if (options.height < kMinHeight || options.height > kMaxSide || options.height % 2 != 0) {
    fail("height " + std::to_string(options.height) + " px: expected an even number in [" +
         std::to_string(kMinHeight) + ", " + std::to_string(kMaxSide) + "]");
  }
  if (!(options.frames_per_sim_second > 0.0) ||
      options.frames_per_sim_second > kMaxFramesPerSimSecond) {
    fail("frames per simulated second " + std::to_string(options.frames_per_sim_second) +
         ": expected a number in (0, " + std::to_string(kMaxFramesPerSimSecond) + "]");
  }
  if (!(options.playback_speed >= 0.0) || !std::isfinite(options.playback_speed)) {
    fail("playback speed " + std::to_string(options.playback_speed) +
         ": expected simulated seconds per video second > 0 (or 0 for the default)");
  }
  if (!options.codec.empty() && options.codec != "avc1" && options.codec != "mp4v") {
    fail("codec '" + options.codec + "': expected avc1 (H.264) or mp4v (MPEG-4 part 2)");
  }
  if (!options.video_path.empty()) create_parent_dir("video", options.video_path);
  if (!options.timeline_path.empty()) create_parent_dir("timeline", options.timeline_path);
}

class Recorder final : public RunObserver, public physics::SubstepSink {
 public:
  explicit Recorder(RecordOptions options)
      : options_(std::move(options)),
        renderer_(render::DrawOptions{cv::Size(options_.width, options_.height),
                                      options_.draw_sonar, options_.draw_camera,
                                      options_.draw_messages, options_.draw_coalitions}),
        timeline_path_(timeline_path_of(options_)) {
    if (!options_.frames_dir.empty()) render::prepare_frames_dir(options_.frames_dir);
  }

  void on_start(const Scene& scene, const RunConfig& config,
                const physics::WorldSnapshot& initial) override {
    world_ = scene.world;
    capability_names_ = scene.mission.capability_names;
    config_ = config;
    task_names_.clear();
    for (const auto& task : scene.mission.tasks)
      task_names_.push_back(task.name);
    title_ = scene.name + " / " + std::string(backend_name(config.backend)) + " / seed " +
             std::to_string(config.seed);
    start_time_ = initial.time;
    frame_index_ = 0;
    samples_.clear();
    timeline_steps_.clear();
    first_step_ = -1;

    const double total_time = config.max_steps * world_.params.step_duration;  // s
    const double speed = options_.playback_speed > 0.0
                             ? options_.playback_speed
                             : std::max(1.0, std::ceil(total_time / kMaxVideoSeconds));
    if (!options_.video_path.empty()) {
      const std::vector<std::string> codecs = options_.codec.empty()
                                                  ? std::vector<std::string>{"avc1", "mp4v"}
                                                  : std::vector<std::string>{options_.codec};
      video_ = std::make_unique<render::VideoFile>(options_.video_path,
                                                   cv::Size(options_.width, options_.height),
                                                   options_.frames_per_sim_second * speed, codecs);
    }

    // Before the first step nobody holds a role.
    robots_.assign(world_.robots.size(), render::RobotView{});
    for (std::size_t i = 0; i < world_.robots.size(); ++i) {
      robots_[i].id = static_cast<coord::RobotId>(i);
      robots_[i].caps = world_.robots[i].caps;
      robots_[i].alive = i >= initial.robots.size() || initial.robots[i].alive;
    }
    tasks_.assign(task_names_.size(), render::TaskView{});
    for (std::size_t t = 0; t < tasks_.size(); ++t) {
      tasks_[t].id = static_cast<coord::TaskId>(t);
      tasks_[t].name = task_names_[t];
    }
    messages_.clear();
    hud_ = render::HudView{};
    hud_.title = title_;
    hud_.max_steps = config.max_steps;
    hud_.time = initial.time;
    hud_.loss = config.loss;
    hud_.failures = config.failures;
    hud_.task_count = static_cast<int>(tasks_.size());
    previous_ = initial;
    emit_frame(initial);
  }

  physics::SubstepSink* substep_sink() override { return this; }
  double sample_period() const override { return 1.0 / options_.frames_per_sim_second; }
  void on_substep(const physics::WorldSnapshot& snapshot) override { samples_.push_back(snapshot); }

  void on_step(const StepView& view) override {
    if (view.world == nullptr) throw std::runtime_error("recording: StepView without a world");
    update_views(view);
    record_timeline(view);

    // The samples of this step in time order: the last step's end, act()'s sub-steps, this end.
    std::vector<const physics::WorldSnapshot*> ordered;
    ordered.push_back(&previous_);
    for (const auto& sample : samples_) {
      if (sample.time > previous_.time + kTimeEpsilon &&
          sample.time < view.world->time - kTimeEpsilon) {
        ordered.push_back(&sample);
      }
    }
    ordered.push_back(view.world);
    std::stable_sort(ordered.begin() + 1, ordered.end() - 1,
                     [](const auto* a, const auto* b) { return a->time < b->time; });

    std::size_t right = 1;
    for (double time = next_frame_time(); time <= view.world->time + kTimeEpsilon;
         time = next_frame_time()) {
      while (right + 1 < ordered.size() && ordered[right]->time < time - kTimeEpsilon)
        ++right;
      const physics::WorldSnapshot& a = *ordered[right - 1];
      const physics::WorldSnapshot& b = *ordered[right];
      if (std::abs(b.time - time) <= kTimeEpsilon) {
        emit_frame(b);
      } else if (std::abs(a.time - time) <= kTimeEpsilon) {
        emit_frame(a);
      } else {
        emit_frame(interpolate(a, b, time));
      }
    }
    previous_ = *view.world;
    samples_.clear();
  }

  void on_end(const RunMetrics& metrics) override {
    if (video_) video_->close();
    if (timeline_path_.empty()) return;
    render::TimelineInput timeline;
    timeline.title =
        title_ + (metrics.completed ? "  -  completed in step " : "  -  incomplete after step ") +
        std::to_string(metrics.steps);
    timeline.step_duration = world_.params.step_duration;
    timeline.max_steps = config_.max_steps;
    timeline.first_step = first_step_ < 0 ? 1 : first_step_;
    timeline.task_names = task_names_;
    timeline.capability_names = capability_names_;
    for (const auto& robot : world_.robots)
      timeline.robots.push_back(robot.caps);
    timeline.steps = timeline_steps_;
    timeline.task_completed_step = metrics.task_completed_step;
    render::write_png(timeline_path_, render::draw_timeline(timeline, options_.width));
  }

 private:
  double next_frame_time() const {
    return start_time_ + frame_index_ / options_.frames_per_sim_second;
  }

  void emit_frame(const physics::WorldSnapshot& snapshot) {
    render::FrameInput input;
    input.world = &world_;
    input.snapshot = snapshot;
    input.robots = robots_;
    // The renderer needs one view per robot of the snapshot.
    input.robots.resize(snapshot.robots.size());
    for (std::size_t i = 0; i < input.robots.size(); ++i) {
      if (input.robots[i].id == coord::kNone) input.robots[i].id = static_cast<coord::RobotId>(i);
    }
    input.tasks = tasks_;
    input.messages = messages_;
    input.hud = hud_;
    input.hud.time = snapshot.time;
    input.capability_names = capability_names_;
    const cv::Mat& frame = renderer_.draw(input);
    if (video_) video_->write(frame);
    if (!options_.frames_dir.empty()) {
      render::write_png(render::frame_png_path(options_.frames_dir, frame_index_), frame);
    }
    ++frame_index_;
  }

  void update_views(const StepView& view) {
    auto alive = [&](std::size_t i) { return i < view.alive.size() ? view.alive[i] : true; };
    for (std::size_t i = 0; i < robots_.size(); ++i) {
      render::RobotView& robot = robots_[i];
      robot.alive = alive(i);
      if (i >= view.agents.size()) continue;
      const coord::AgentState& agent = view.agents[i];
      robot.role = agent.role;
      robot.role_task = agent.role_task;
      robot.executing = agent.executing;
      robot.leader = agent.leader;
      robot.coalition = agent.coalition;
    }

    for (std::size_t t = 0; t < tasks_.size(); ++t) {
      render::TaskView& task = tasks_[t];
      task.believers.fill(0);
      bool executed = false;
      bool auctioned = false;
      for (std::size_t i = 0; i < view.agents.size(); ++i) {
        if (!alive(i)) continue;
        const coord::AgentState& agent = view.agents[i];
        if (t < agent.tasks.size()) {
          ++task.believers[static_cast<std::size_t>(agent.tasks[t].status)];
        }
        executed = executed || agent.executing == static_cast<coord::TaskId>(t);
        auctioned = auctioned || (agent.role == coord::Role::auctioneer &&
                                  agent.role_task == static_cast<coord::TaskId>(t));
      }
      const bool done = t < view.truth_done.size() && view.truth_done[t];
      task.truth = done        ? coord::TaskStatus::completed
                   : executed  ? coord::TaskStatus::under_execution
                   : auctioned ? coord::TaskStatus::under_auction
                               : coord::TaskStatus::free;
    }

    messages_.clear();
    for (const Reception& reception : view.receptions) {
      const coord::Message* message = carried_message(view, reception);
      if (message == nullptr) continue;
      messages_.push_back(
          {message->sender, reception.receiver, message->type, reception.delivered});
    }

    hud_.step = view.step;
    hud_.time = view.time;
    hud_.crashed = 0;
    for (std::size_t i = 0; i < robots_.size(); ++i)
      hud_.crashed += alive(i) ? 0 : 1;
    hud_.tasks_done =
        static_cast<int>(std::count(view.truth_done.begin(), view.truth_done.end(), true));
    if (view.metrics != nullptr) {
      hud_.messages = view.metrics->messages;
      hud_.delivered = view.metrics->delivered;
      hud_.lost = view.metrics->lost;
    }
  }

  void record_timeline(const StepView& view) {
    if (first_step_ < 0) first_step_ = view.step;
    std::vector<render::TimelineSample> samples(robots_.size());
    for (std::size_t i = 0; i < robots_.size(); ++i) {
      samples[i] = {robots_[i].alive, robots_[i].role, robots_[i].role_task, robots_[i].executing};
    }
    // Steps arrive in order; should one be skipped, the gap repeats this picture.
    const std::size_t index = static_cast<std::size_t>(std::max(0, view.step - first_step_));
    while (timeline_steps_.size() < index)
      timeline_steps_.push_back(samples);
    if (timeline_steps_.size() == index) timeline_steps_.push_back(std::move(samples));
  }

  RecordOptions options_;
  render::FrameRenderer renderer_;
  std::string timeline_path_;
  std::unique_ptr<render::VideoFile> video_;

  physics::WorldModel world_;
  RunConfig config_;
  std::vector<std::string> task_names_;
  std::vector<std::string> capability_names_;  // the mission's
  std::string title_;
  double start_time_ = 0.0;  // s
  int frame_index_ = 0;

  physics::WorldSnapshot previous_;
  std::vector<physics::WorldSnapshot> samples_;
  std::vector<render::RobotView> robots_;
  std::vector<render::TaskView> tasks_;
  std::vector<render::MessageView> messages_;
  render::HudView hud_;

  int first_step_ = -1;
  std::vector<std::vector<render::TimelineSample>> timeline_steps_;
};

}  // namespace

std::unique_ptr<RunObserver> make_render_recorder(const RecordOptions& options) {
  check_options(options);
  return std::make_unique<Recorder>(options);
}

}  // namespace cobuild::sim
