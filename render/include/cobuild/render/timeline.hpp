#pragma once
// The picture of who did what when: one row per robot, steps across, the task each robot executed
// and the role it held as coloured spans, crashes and task completions marked.
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "cobuild/coord/agent.hpp"
#include "cobuild/coord/types.hpp"

namespace cobuild::render {

struct TimelineSample {
  bool alive = true;
  coord::Role role = coord::Role::idle;
  coord::TaskId role_task = coord::kNone;
  coord::TaskId executing = coord::kNone;
};

struct TimelineInput {
  std::string title;
  double step_duration = 1.0;           // s
  int max_steps = 0;                    // steps the time axis spans (at least the recorded ones)
  int first_step = 1;                   // the step steps[0] shows
  std::vector<std::string> task_names;  // id order
  std::vector<coord::CapabilitySet> robots;  // id order
  // The mission's capability names (index order), for the robot labels.
  std::vector<std::string> capability_names = coord::paper_capability_names();
  // steps[s][r]: robot r during step first_step + s.
  std::vector<std::vector<TimelineSample>> steps;
  std::vector<int> task_completed_step;  // per task, -1 when never completed
};

struct TimelineLayout {
  cv::Size size;
  cv::Rect plot;        // all rows, time across
  int row_height = 0;   // px per robot
  int label_width = 0;  // px of the robot labels left of the plot
  cv::Rect legend;
  int step_count = 0;  // steps the plot spans
  int first_step = 1;  // the step at the plot's left edge
  cv::Rect row(int robot) const;
  cv::Rect task_band(int robot) const;  // upper part of the row: executed task
  cv::Rect role_band(int robot) const;  // lower part: role
  // Left pixel column of step `step`; first_step + step_count gives the plot's right edge.
  int step_x(int step) const;
};

TimelineLayout timeline_layout(const TimelineInput& input, int width);

// Throws std::invalid_argument when samples and robots disagree or width is too small.
cv::Mat draw_timeline(const TimelineInput& input, int width);

}  // namespace cobuild::render
