#include "cobuild/render/timeline.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include <opencv2/imgproc.hpp>

#include "cobuild/render/frame.hpp"
#include "cobuild/render/palette.hpp"
#include "draw.hpp"

namespace cobuild::render {

namespace {

using coord::Role;

constexpr int kMinWidth = 320;  // px
const cv::Scalar& kPaper = palette::kTimelinePaper;
const cv::Scalar& kRowBackground = palette::kTimelineRow;
const cv::Scalar& kDead = palette::kTimelineDead;
const cv::Scalar kInk{30, 30, 30};

int px(double v) {
  return static_cast<int>(std::lround(v));
}
double ui_scale(int width) {
  return std::clamp(width / 1280.0, 0.5, 2.0);
}
draw::Font font(int width, double base) {
  return {base * ui_scale(width), 1};
}

std::string completion_label(std::size_t task) {
  char label[24];
  std::snprintf(label, sizeof label, "T%zu", task);
  return label;
}

struct LegendEntry {
  std::string name;
  cv::Scalar colour;
};

std::vector<LegendEntry> legend_entries(const TimelineInput& input) {
  std::vector<LegendEntry> entries;
  for (std::size_t t = 0; t < input.task_names.size(); ++t) {
    std::string name = completion_label(t);
    name += ' ';
    name += input.task_names[t];
    entries.push_back({name, palette::task_colour(static_cast<coord::TaskId>(t))});
  }
  // Idle leaves the role band empty.
  entries.push_back({"role idle", palette::kTimelineRow});
  for (const Role role : {Role::auctioneer, Role::leader, Role::member}) {
    std::string name = "role ";
    name += coord::role_name(role);
    entries.push_back({name, palette::role_colour(role)});
  }
  return entries;
}

// Lays the legend out in rows; returns the row each entry lands in and its x.
struct LegendPlacement {
  std::vector<cv::Point> positions;  // x, row index
  int rows = 0;
};

LegendPlacement place_legend(const std::vector<LegendEntry>& entries, int left, int right,
                             int width) {
  const draw::Font legend_font = font(width, 0.42);
  const int swatch = px(14 * ui_scale(width));
  LegendPlacement placement;
  int x = left;
  int row = 0;
  // Fixed markers (crash, completion) open the first row.
  x += px(190 * ui_scale(width));
  for (const auto& entry : entries) {
    const int entry_width = swatch + px(6 * ui_scale(width)) +
                            draw::text_size(entry.name, legend_font).width +
                            px(16 * ui_scale(width));
    if (x + entry_width > right && x > left) {
      x = left;
      ++row;
    }
    placement.positions.emplace_back(x, row);
    x += entry_width;
  }
  placement.rows = row + 1;
  return placement;
}

// Completion labels above the rows: each goes on the first line where it overlaps no label
// placed before it (tasks in completion order). line[t] is -1 for tasks never completed.
struct CompletionPlacement {
  std::vector<int> line;
  int lines = 1;
};

CompletionPlacement place_completions(const TimelineInput& input, const TimelineLayout& layout,
                                      int width) {
  const draw::Font small = font(width, 0.4);
  const double k = ui_scale(width);
  CompletionPlacement placement;
  placement.line.assign(input.task_completed_step.size(), -1);
  std::vector<std::size_t> order;
  for (std::size_t t = 0; t < input.task_completed_step.size(); ++t) {
    if (input.task_completed_step[t] >= input.first_step) order.push_back(t);
  }
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return input.task_completed_step[a] < input.task_completed_step[b];
  });
  std::vector<int> line_end;  // px, right edge of the last label on each line
  for (const std::size_t t : order) {
    const int x = layout.step_x(input.task_completed_step[t] + 1) - px(3 * k);
    const int right = x + px(9 * k) + draw::text_size(completion_label(t), small).width + px(4 * k);
    std::size_t line = 0;
    while (line < line_end.size() && line_end[line] > x)
      ++line;
    if (line == line_end.size()) line_end.push_back(right);
    line_end[line] = right;
    placement.line[t] = static_cast<int>(line);
  }
  placement.lines = std::max<int>(1, static_cast<int>(line_end.size()));
  return placement;
}

}  // namespace

cv::Rect TimelineLayout::row(int robot) const {
  return {plot.x, plot.y + robot * row_height, plot.width, row_height - 2};
}

cv::Rect TimelineLayout::task_band(int robot) const {
  const cv::Rect r = row(robot);
  return {r.x, r.y, r.width, r.height * 3 / 5};
}

cv::Rect TimelineLayout::role_band(int robot) const {
  const cv::Rect r = row(robot);
  const int top = r.height * 3 / 5;
  return {r.x, r.y + top, r.width, r.height - top};
}

int TimelineLayout::step_x(int step) const {
  if (step_count <= 0) return plot.x;
  return plot.x +
         static_cast<int>((static_cast<long>(step - first_step) * plot.width) / step_count);
}

TimelineLayout timeline_layout(const TimelineInput& input, int width) {
  if (width < kMinWidth) {
    throw std::invalid_argument("draw_timeline: width " + std::to_string(width) +
                                " is below the minimum " + std::to_string(kMinWidth));
  }
  const double k = ui_scale(width);
  TimelineLayout layout;
  layout.first_step = input.first_step;
  layout.step_count =
      std::max<int>(input.max_steps - input.first_step + 1, static_cast<int>(input.steps.size()));
  layout.step_count = std::max(layout.step_count, 1);
  layout.row_height = std::max(12, px(26 * k));
  layout.label_width = px(110 * k);
  const int margin = px(12 * k);
  const int title_height = px(30 * k);
  const int axis_height = px(26 * k);
  const int robots = static_cast<int>(input.robots.size());
  layout.plot = cv::Rect(layout.label_width, title_height, width - layout.label_width - margin,
                         robots * layout.row_height);
  // The completion labels' lines sit between the title and the rows.
  layout.plot.y += place_completions(input, layout, width).lines * px(15 * k) + px(4 * k);
  const auto entries = legend_entries(input);
  const LegendPlacement placement = place_legend(entries, margin, width - margin, width);
  const int legend_line = px(20 * k);
  layout.legend = cv::Rect(margin, layout.plot.y + layout.plot.height + axis_height,
                           width - 2 * margin, placement.rows * legend_line + margin);
  layout.size = cv::Size(width, layout.legend.y + layout.legend.height);
  return layout;
}

cv::Mat draw_timeline(const TimelineInput& input, int width) {
  for (const auto& step : input.steps) {
    if (step.size() != input.robots.size()) {
      throw std::invalid_argument("draw_timeline: a step has " + std::to_string(step.size()) +
                                  " robot samples for " + std::to_string(input.robots.size()) +
                                  " robots");
    }
  }
  const TimelineLayout layout = timeline_layout(input, width);
  const double k = ui_scale(width);
  cv::Mat image(layout.size, CV_8UC3, kPaper);
  const draw::Font title_font = font(width, 0.55);
  const draw::Font small = font(width, 0.4);
  draw::text(image, input.title, cv::Point(px(12 * k), px(21 * k)), title_font, kInk);

  const int steps = static_cast<int>(input.steps.size());
  const int robots = static_cast<int>(input.robots.size());
  for (int r = 0; r < robots; ++r) {
    const cv::Rect row = layout.row(r);
    cv::rectangle(image, row, kRowBackground, cv::FILLED);
    std::string robot_label = "R";
    robot_label += std::to_string(r);
    robot_label += ' ';
    robot_label +=
        capability_letters(input.robots[static_cast<std::size_t>(r)], input.capability_names);
    draw::text(image, robot_label, cv::Point(px(8 * k), row.y + row.height - px(7 * k)), small,
               kInk);

    // Spans: runs of equal samples drawn as one rectangle each.
    int crash_step = coord::kNone;
    int start = 0;
    while (start < steps) {
      const TimelineSample& first =
          input.steps[static_cast<std::size_t>(start)][static_cast<std::size_t>(r)];
      int end = start + 1;
      while (end < steps) {
        const TimelineSample& next =
            input.steps[static_cast<std::size_t>(end)][static_cast<std::size_t>(r)];
        if (next.alive != first.alive || next.role != first.role ||
            next.executing != first.executing) {
          break;
        }
        ++end;
      }
      const int x0 = layout.step_x(input.first_step + start);
      const int x1 = layout.step_x(input.first_step + end);
      const cv::Rect task = layout.task_band(r);
      const cv::Rect role = layout.role_band(r);
      if (!first.alive) {
        if (crash_step == coord::kNone) crash_step = input.first_step + start;
        cv::rectangle(image, cv::Rect(x0, row.y, x1 - x0, row.height), kDead, cv::FILLED);
      } else {
        if (first.executing != coord::kNone) {
          cv::rectangle(image, cv::Rect(x0, task.y, x1 - x0, task.height),
                        palette::task_colour(first.executing), cv::FILLED);
        }
        if (first.role != Role::idle) {
          cv::rectangle(image, cv::Rect(x0, role.y, x1 - x0, role.height),
                        palette::role_colour(first.role), cv::FILLED);
        }
      }
      start = end;
    }
    if (crash_step != coord::kNone) {
      const int x = layout.step_x(crash_step);
      const int h = row.height / 2;
      const cv::Point centre(x, row.y + row.height / 2);
      cv::line(image, centre + cv::Point(-h, -h), centre + cv::Point(h, h), palette::kCrash, 3,
               cv::LINE_AA);
      cv::line(image, centre + cv::Point(-h, h), centre + cv::Point(h, -h), palette::kCrash, 3,
               cv::LINE_AA);
      draw::text(image, "crash", cv::Point(x + h + 3, row.y + row.height - px(6 * k)), small,
                 palette::kText);
    }
  }

  // Time axis.
  const int axis_y = layout.plot.y + layout.plot.height;
  cv::line(image, cv::Point(layout.plot.x, axis_y), cv::Point(layout.plot.br().x, axis_y), kInk, 1);
  const int tick_every = layout.step_count <= 50 ? 5 : (layout.step_count <= 250 ? 25 : 100);
  for (int s = 0; s <= layout.step_count; s += tick_every) {
    // Boundary s closes step first_step + s - 1.
    const int x = layout.step_x(input.first_step + s);
    cv::line(image, cv::Point(x, axis_y), cv::Point(x, axis_y + px(5 * k)), kInk, 1);
    draw::centred_text(image, std::to_string(input.first_step - 1 + s),
                       cv::Point2d(x, axis_y + px(14 * k)), small, kInk);
  }
  draw::text(image, "step", cv::Point(px(8 * k), axis_y + px(18 * k)), small, kInk);

  // Task completions: a line at the end of the completing step, the task's name above the rows.
  const int band_line = px(15 * k);
  const CompletionPlacement completions = place_completions(input, layout, width);
  for (std::size_t t = 0; t < input.task_completed_step.size(); ++t) {
    if (completions.line[t] < 0) continue;
    const int x = layout.step_x(input.task_completed_step[t] + 1);
    const cv::Scalar colour = palette::task_colour(static_cast<coord::TaskId>(t));
    const int y = layout.plot.y - px(6 * k) - completions.line[t] * band_line;
    draw::dashed_line(image, cv::Point2d(x, y - px(4 * k)), cv::Point2d(x, axis_y), kInk, 1, 4, 3);
    cv::rectangle(image, cv::Rect(x - px(3 * k), y - px(9 * k), px(7 * k), px(9 * k)), colour,
                  cv::FILLED);
    draw::text(image, completion_label(t), cv::Point(x + px(6 * k), y), small, kInk);
  }

  // Legend.
  const auto entries = legend_entries(input);
  const LegendPlacement placement =
      place_legend(entries, layout.legend.x, layout.legend.br().x, width);
  const int legend_line = px(20 * k);
  const int swatch = px(14 * k);
  const int top = layout.legend.y + px(4 * k);
  {
    const cv::Point centre(layout.legend.x + swatch / 2, top + swatch / 2);
    const int h = swatch / 2;
    cv::rectangle(image, cv::Rect(layout.legend.x, top, swatch, swatch), kDead, cv::FILLED);
    cv::line(image, centre + cv::Point(-h, -h), centre + cv::Point(h, h), palette::kCrash, 2);
    cv::line(image, centre + cv::Point(-h, h), centre + cv::Point(h, -h), palette::kCrash, 2);
    draw::text(image, "crashed", cv::Point(layout.legend.x + swatch + px(6 * k), top + swatch),
               small, kInk);
    const int x = layout.legend.x + px(95 * k);
    draw::dashed_line(image, cv::Point2d(x + swatch / 2, top),
                      cv::Point2d(x + swatch / 2, top + swatch), kInk, 1, 4, 3);
    draw::text(image, "completed", cv::Point(x + swatch + px(2 * k), top + swatch), small, kInk);
  }
  for (std::size_t e = 0; e < entries.size(); ++e) {
    const cv::Point at = placement.positions[e];
    const int y = top + at.y * legend_line;
    cv::rectangle(image, cv::Rect(at.x, y, swatch, swatch), entries[e].colour, cv::FILLED);
    cv::rectangle(image, cv::Rect(at.x, y, swatch, swatch), kInk, 1);
    draw::text(image, entries[e].name, cv::Point(at.x + swatch + px(6 * k), y + swatch), small,
               kInk);
  }
  return image;
}

}  // namespace cobuild::render
