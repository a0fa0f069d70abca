#include "cobuild/render/frame.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <utility>

#include <opencv2/imgproc.hpp>

#include "cobuild/render/palette.hpp"
#include "draw.hpp"
#include "frame_parts.hpp"

namespace cobuild::render {

namespace {

using namespace frame_parts;
using coord::Role;
using coord::TaskStatus;

constexpr int kMinWidth = 320;   // px
constexpr int kMinHeight = 200;  // px

// Robot labels name tasks by id; the task panel maps ids to names.
std::string task_label(coord::TaskId task) {
  return format("T%d", task);
}

std::string role_line(const RobotView& robot) {
  if (!robot.alive) return "CRASHED";
  switch (robot.role) {
    case Role::idle:
      return robot.executing == coord::kNone ? "idle" : "idle " + task_label(robot.executing);
    case Role::auctioneer:
      return "auct " + task_label(robot.role_task);
    case Role::leader:
      return "lead " + task_label(robot.role_task);
    case Role::member:
      return "memb " + task_label(robot.role_task);
  }
  return "";
}

// `text`, cut with ".." to fit `width` px.
std::string fit_text(std::string text, const draw::Font& font, int width) {
  if (draw::text_size(text, font).width <= width) return text;
  while (text.size() > 1 && draw::text_size(text + "..", font).width > width)
    text.pop_back();
  return text + "..";
}

// ---- static layer -----------------------------------------------------------------------------

// The half extent of the block meant for slot `slot` of site `site` (of the first kind when no
// object is).
coord::Vec2 slot_block_half_extent(const physics::WorldModel& world, int site, int slot) {
  for (const auto& object : world.objects) {
    if (object.site == site && object.slot == slot)
      return physics::kind_of(world, object).half_extent;
  }
  return world.block_kinds.empty() ? physics::BlockKindSpec{}.half_extent
                                   : world.block_kinds.front().half_extent;
}

// The corners of a box of `half` (m) at `centre` turned by `angle`, in pixels.
void box_corners_px(const FrameLayout& layout, coord::Vec2 centre, coord::Vec2 half, double angle,
                    cv::Point2d corners[4]) {
  const double signs[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
  for (int k = 0; k < 4; ++k) {
    const coord::Vec2 d = physics::rotate({signs[k][0] * half.x, signs[k][1] * half.y}, angle);
    corners[k] = layout.to_pixel(centre.x + d.x, centre.y + d.y);
  }
}

void draw_rect_world(cv::Mat& image, const FrameLayout& layout, const physics::Rect& rect,
                     const cv::Scalar& colour, int thickness) {
  const cv::Point2d a =
      layout.to_pixel(rect.center.x - rect.half_extent.x, rect.center.y + rect.half_extent.y);
  const cv::Point2d b =
      layout.to_pixel(rect.center.x + rect.half_extent.x, rect.center.y - rect.half_extent.y);
  cv::rectangle(image, draw::fixed(a), draw::fixed(b), colour, thickness, cv::LINE_AA,
                draw::kShift);
}

void draw_dashed_box(cv::Mat& image, const cv::Point2d corners[4], const cv::Scalar& colour) {
  for (int i = 0; i < 4; ++i) {
    draw::dashed_line(image, corners[i], corners[(i + 1) % 4], colour, 1, 4.0, 3.0);
  }
}

void draw_legend(cv::Mat& image, const FrameLayout& layout) {
  const draw::Font small = font(layout.size, 0.4);
  const double k = ui_scale(layout.size);
  const int line_height = std::max(11, px(17 * k));
  struct Entry {
    const char* name;
    cv::Scalar colour;
  };
  const Entry roles[] = {{"idle", palette::kRobotIdle},
                         {"auctioneer", palette::kRobotAuctioneer},
                         {"leader", palette::kRobotLeader},
                         {"member", palette::kRobotMember}};
  const int x = layout.panel.x + px(10 * k);
  const int column = layout.panel.width / 2;
  // Four legend lines, the last one clear of the frame's bottom edge.
  int y = layout.panel.y + layout.panel.height - px(3.4 * line_height);
  const double r = 5.0 * std::max(0.7, k);
  for (int i = 0; i < 4; ++i) {
    const cv::Point2d centre(x + (i % 2) * column + r, y + (i / 2) * line_height - r);
    draw::circle(image, centre, r, roles[i].colour, cv::FILLED);
    draw::text(image, roles[i].name, cv::Point(px(centre.x + 2 * r), y + (i / 2) * line_height),
               small, palette::kText);
  }
  y += 2 * line_height;
  {
    const cv::Point2d centre(x + r, y - r);
    draw::circle(image, centre, r, palette::kRobotCrashedFill, cv::FILLED);
    draw::line(image, centre + cv::Point2d(-r, -r), centre + cv::Point2d(r, r), palette::kCrash, 2);
    draw::line(image, centre + cv::Point2d(-r, r), centre + cv::Point2d(r, -r), palette::kCrash, 2);
    draw::text(image, "crashed", cv::Point(px(centre.x + 2 * r), y), small, palette::kText);
    const cv::Point2d a(x + column, y - r);
    draw::line(image, a, a + cv::Point2d(3 * r, 0), palette::kCoalition, 3);
    draw::text(image, "coalition", cv::Point(px(a.x + 4 * r), y), small, palette::kText);
  }
  y += line_height;
  {
    const cv::Point2d a(x, y - r);
    draw::line(image, a, a + cv::Point2d(3 * r, 0), palette::kDelivered, 1);
    draw::text(image, "delivered", cv::Point(px(a.x + 4 * r), y), small, palette::kText);
    const cv::Point2d b(x + column, y - r);
    draw::dashed_line(image, b, b + cv::Point2d(3 * r, 0), palette::kLost, 1, 4, 3);
    draw::text(image, "lost", cv::Point(px(b.x + 4 * r), y), small, palette::kText);
  }
}

void draw_static_layer(cv::Mat& image, const physics::WorldModel& world,
                       const FrameLayout& layout) {
  image.setTo(palette::kBackground);
  cv::rectangle(image, layout.arena, palette::kFloor, cv::FILLED);

  // Construction sites and their slots (turned as the blocks will rest in them) with their
  // construction order.
  const draw::Font slot_font = font(layout.size, 0.4);
  for (std::size_t site_index = 0; site_index < world.sites.size(); ++site_index) {
    const auto& site = world.sites[site_index];
    if (site.angle == 0.0) {
      draw_rect_world(image, layout, site.area, palette::kSite, cv::FILLED);
      draw_rect_world(image, layout, site.area, palette::kSlot, 1);
    } else {
      cv::Point2d corners[4];
      box_corners_px(layout, site.area.center, site.area.half_extent, site.angle, corners);
      draw::polygon(image, corners, 4, palette::kSite);
      draw::polyline(image, corners, 4, true, palette::kSlot, 1);
    }
    for (std::size_t s = 0; s < site.slots.size(); ++s) {
      const auto& slot = site.slots[s];
      const coord::Vec2 half =
          slot_block_half_extent(world, static_cast<int>(site_index), static_cast<int>(s));
      cv::Point2d corners[4];
      box_corners_px(layout, slot.position, half, slot.angle, corners);
      draw_dashed_box(image, corners, palette::kSlot);
      draw::centred_text(image, std::to_string(slot.order), layout.to_pixel(slot.position),
                         slot_font, palette::kSlot);
    }
  }

  for (const auto& obstacle : world.obstacles) {
    draw_rect_world(image, layout, obstacle, palette::kObstacle, cv::FILLED);
  }
  // Walls around the arena.
  const int wall = std::max(2, px(0.12 * layout.scale));
  cv::rectangle(image, layout.arena - cv::Point(wall / 2, wall / 2) + cv::Size(wall, wall),
                palette::kWall, wall);

  cv::rectangle(image, layout.hud, cv::Scalar(20, 20, 20), cv::FILLED);
  draw_legend(image, layout);
}

// ---- dynamic layers ---------------------------------------------------------------------------

cv::Point2d robot_pixel(const FrameInput& input, const FrameLayout& layout, coord::RobotId id) {
  const auto& pose = input.snapshot.robots[static_cast<std::size_t>(id)].pose;
  return layout.to_pixel(pose.x, pose.y);
}

bool valid_robot(const FrameInput& input, coord::RobotId id) {
  return id >= 0 && static_cast<std::size_t>(id) < input.snapshot.robots.size();
}

void draw_blocks(cv::Mat& image, const FrameInput& input, const FrameLayout& layout) {
  const auto& world = *input.world;
  const draw::Font block_font = font(layout.size, 0.38);
  for (const auto& block : input.snapshot.blocks) {
    if (block.id < 0 || static_cast<std::size_t>(block.id) >= world.objects.size()) continue;
    const auto& object = world.objects[static_cast<std::size_t>(block.id)];
    const auto& kind = physics::kind_of(world, object);
    cv::Point2d corners[4];
    box_corners_px(layout, {block.pose.x, block.pose.y}, kind.half_extent, block.pose.theta,
                   corners);
    draw::polygon(image, corners, 4, palette::block_colour(kind));
    draw::polyline(image, corners, 4, true,
                   block.placed ? palette::kPlaced : palette::block_outline(kind),
                   block.placed ? 3 : 1);
    const cv::Scalar text_colour = palette::block_text(kind);
    // A trailing '?' marks a block no robot has found yet.
    std::string name = object.name.empty() ? format("O%d", block.id) : object.name;
    if (!block.found) name += '?';
    draw::centred_text(image, name, layout.to_pixel(block.pose.x, block.pose.y), block_font,
                       text_colour);
  }
}

void draw_coalitions(cv::Mat& image, const FrameInput& input, const FrameLayout& layout) {
  for (const auto& robot : input.robots) {
    if (!robot.alive || robot.role != Role::leader) continue;
    const cv::Point2d from = robot_pixel(input, layout, robot.id);
    for (const coord::RobotId member : robot.coalition) {
      if (member == robot.id || !valid_robot(input, member)) continue;
      draw::line(image, from, robot_pixel(input, layout, member), palette::kCoalition, 3);
    }
  }
}

void draw_messages(cv::Mat& image, const FrameInput& input, const FrameLayout& layout) {
  const double head = std::max(4.0, 7.0 * ui_scale(layout.size));
  for (const auto& message : input.messages) {
    if (!valid_robot(input, message.sender) || !valid_robot(input, message.receiver) ||
        message.sender == message.receiver) {
      continue;
    }
    const cv::Point2d a = robot_pixel(input, layout, message.sender);
    const cv::Point2d b = robot_pixel(input, layout, message.receiver);
    const cv::Point2d d = b - a;
    const double length = std::hypot(d.x, d.y);
    // Stop at the receiver's body so the head stays visible.
    const double body_px =
        robot_kind(*input.world, static_cast<std::size_t>(message.receiver)).radius * layout.scale;
    if (length <= body_px * 2.0) continue;
    const cv::Point2d tip = b - d * (body_px / length);
    if (message.delivered) {
      draw::line(image, a, tip, palette::kDelivered, 1);
      draw::arrow_head(image, a, tip, palette::kDelivered, head, 1);
    } else {
      draw::dashed_line(image, a, tip, palette::kLost, 1, 8.0, 6.0);
      draw::arrow_head(image, a, tip, palette::kLost, head, 1);
    }
  }
}

void draw_robots(cv::Mat& image, const FrameInput& input, const FrameLayout& layout) {
  const draw::Font label_font = font(layout.size, 0.36);
  for (std::size_t i = 0; i < input.snapshot.robots.size(); ++i) {
    const auto& snapshot = input.snapshot.robots[i];
    const RobotView& view = input.robots[i];
    const bool alive = snapshot.alive && view.alive;
    const double r = std::max(3.0, robot_kind(*input.world, i).radius * layout.scale);
    const cv::Point2d centre = layout.to_pixel(snapshot.pose.x, snapshot.pose.y);
    if (alive) {
      draw::circle(image, centre, r, palette::role_colour(view.role), cv::FILLED);
      draw::circle(image, centre, r, cv::Scalar(15, 15, 15), 1);
      // Heading as a nose from the rim inwards, leaving the centre in the role colour.
      draw::line(image, heading_point(centre, snapshot.pose.theta, 0.4 * r),
                 heading_point(centre, snapshot.pose.theta, 1.25 * r), cv::Scalar(15, 15, 15),
                 std::max(2, px(r / 5)));
    } else {
      draw::circle(image, centre, r, palette::kRobotCrashedFill, cv::FILLED);
      draw::circle(image, centre, r, palette::kCrash, 2);
      const double d = 0.8 * r;
      const int thickness = std::max(2, px(r / 3));
      draw::line(image, centre + cv::Point2d(-d, -d), centre + cv::Point2d(d, d), palette::kCrash,
                 thickness);
      draw::line(image, centre + cv::Point2d(-d, d), centre + cv::Point2d(d, -d), palette::kCrash,
                 thickness);
    }
  }
  // Labels last so no body hides them.
  for (std::size_t i = 0; i < input.snapshot.robots.size(); ++i) {
    const auto& snapshot = input.snapshot.robots[i];
    const RobotView& view = input.robots[i];
    const double r = std::max(3.0, robot_kind(*input.world, i).radius * layout.scale);
    const cv::Point2d centre = layout.to_pixel(snapshot.pose.x, snapshot.pose.y);
    const int line_height = draw::text_size("R", label_font).height + 4;
    const bool alive = snapshot.alive && view.alive;
    const std::string id_line =
        format("R%d %s", view.id, capability_letters(view.caps, input.capability_names).c_str());
    const std::string role = role_line(view);
    // Right of the body, or left of it where the right would run past the arena's edge.
    const int width = std::max(draw::text_size(id_line, label_font).width,
                               draw::text_size(role, label_font).width);
    cv::Point origin(px(centre.x + 0.8 * r), px(centre.y - 0.8 * r));
    if (origin.x + width > layout.arena.br().x) origin.x = px(centre.x - 0.8 * r) - width;
    draw::label(image, id_line, origin, label_font, palette::kText, cv::Scalar(30, 30, 30));
    draw::label(image, role, origin + cv::Point(0, line_height), label_font,
                alive ? palette::kText : cv::Scalar(255, 255, 255),
                alive ? palette::role_colour(view.role) * 0.6 : palette::kCrash);
  }
}

std::string hud_line(const HudView& hud) {
  return format(
      "%s  |  step %d/%d  t %.1f s  |  loss %.0f%%  |  failures %d, crashed %d  |  messages %ld "
      "(delivered %ld, lost %ld)  |  tasks %d/%d",
      hud.title.c_str(), hud.step, hud.max_steps, hud.time, hud.loss * 100.0, hud.failures,
      hud.crashed, hud.messages, hud.delivered, hud.lost, hud.tasks_done, hud.task_count);
}

// `area` is the HUD bar's own pixels.
void draw_hud(cv::Mat& area, const std::string& line, const FrameLayout& layout) {
  const draw::Font hud_font = font(layout.size, 0.48);
  const cv::Size size = draw::text_size(line, hud_font);
  draw::text(area, line,
             cv::Point(px(8 * ui_scale(layout.size)), (layout.hud.height + size.height) / 2),
             hud_font, palette::kText);
}

void draw_task_panel(cv::Mat& image, const FrameInput& input, const FrameLayout& layout) {
  const double k = ui_scale(layout.size);
  const draw::Font header_font = font(layout.size, 0.42);
  const draw::Font row_font = font(layout.size, 0.38);
  const int x0 = layout.panel.x + px(10 * k);
  const int count_width = px(28 * k);
  const int counts_x = layout.panel.x + layout.panel.width - 4 * count_width - px(4 * k);
  int y = layout.panel.y + px(18 * k);
  draw::text(image, "task (true state)", cv::Point(x0, y), header_font, palette::kText);
  static const char* status_letters[coord::kTaskStatusCount] = {"F", "A", "E", "C"};
  for (int s = 0; s < coord::kTaskStatusCount; ++s) {
    draw::text(image, status_letters[s], cv::Point(counts_x + s * count_width + px(6 * k), y),
               header_font, palette::status_colour(static_cast<TaskStatus>(s)));
  }
  y += px(6 * k);
  const int legend_top = layout.panel.y + layout.panel.height - px(5 * 17 * k) - px(8 * k);
  const int available = legend_top - y;
  const int count = static_cast<int>(input.tasks.size());
  if (count == 0) return;
  const int row = std::clamp(available / count, 6, px(22 * k));
  const draw::Font fitted{std::min(row_font.scale, std::max(0.25, row * 0.024)), 1};
  for (const TaskView& task : input.tasks) {
    const cv::Rect chip(x0, y + 2, std::max(4, px(10 * k)), std::max(3, row - 4));
    cv::rectangle(image, chip, palette::status_colour(task.truth), cv::FILLED);
    const int text_y = y + row - std::max(1, row / 4);
    const int name_x = chip.x + chip.width + px(6 * k);
    draw::text(image,
               fit_text(format("%d %s", task.id, task.name.c_str()), fitted,
                        counts_x - name_x - px(4 * k)),
               cv::Point(name_x, text_y), fitted, palette::kText);
    for (int s = 0; s < coord::kTaskStatusCount; ++s) {
      const int believers = task.believers[static_cast<std::size_t>(s)];
      const cv::Scalar colour = believers > 0 ? palette::status_colour(static_cast<TaskStatus>(s))
                                              : cv::Scalar(90, 90, 90);
      draw::text(image, std::to_string(believers),
                 cv::Point(counts_x + s * count_width + px(6 * k), text_y), fitted, colour);
    }
    y += row;
  }
}

void check_input(const FrameInput& input, const DrawOptions& options) {
  if (input.world == nullptr) throw std::invalid_argument("draw_frame: FrameInput.world is null");
  if (options.size.width < kMinWidth || options.size.height < kMinHeight) {
    throw std::invalid_argument(format("draw_frame: frame size %dx%d is below the minimum %dx%d",
                                       options.size.width, options.size.height, kMinWidth,
                                       kMinHeight));
  }
  if (input.robots.size() != input.snapshot.robots.size()) {
    throw std::invalid_argument(format("draw_frame: %zu robot views for %zu robots in the snapshot",
                                       input.robots.size(), input.snapshot.robots.size()));
  }
  const auto& world = *input.world;
  for (const auto& object : world.objects) {
    if (object.kind < 0 || static_cast<std::size_t>(object.kind) >= world.block_kinds.size()) {
      throw std::invalid_argument(format("draw_frame: object %d has block kind %d of %zu",
                                         object.id, object.kind, world.block_kinds.size()));
    }
  }
}

void restore_outside(cv::Mat& frame, const cv::Mat& static_layer, const cv::Rect& arena) {
  const cv::Rect whole(0, 0, frame.cols, frame.rows);
  const cv::Rect inner = arena & whole;
  const cv::Rect strips[4] = {
      cv::Rect(0, 0, frame.cols, inner.y),                                       // above
      cv::Rect(0, inner.br().y, frame.cols, frame.rows - inner.br().y),          // below
      cv::Rect(0, inner.y, inner.x, inner.height),                               // left
      cv::Rect(inner.br().x, inner.y, frame.cols - inner.br().x, inner.height),  // right
  };
  for (const cv::Rect& strip : strips) {
    if (strip.area() > 0) static_layer(strip).copyTo(frame(strip));
  }
}

}  // namespace

cv::Point2d FrameLayout::to_pixel(coord::Vec2 world) const {
  return {origin.x + world.x * scale, origin.y - world.y * scale};
}

FrameLayout frame_layout(const physics::WorldModel& world, cv::Size size) {
  FrameLayout layout;
  layout.size = size;
  const double k = ui_scale(size);
  const int hud_height = std::max(16, px(28 * k));
  const int panel_width = std::max(150, px(size.width * 0.25));
  const int margin = std::max(6, px(14 * k));
  layout.hud = cv::Rect(0, 0, size.width, hud_height);
  layout.panel =
      cv::Rect(size.width - panel_width, hud_height, panel_width, size.height - hud_height);
  const double available_width = size.width - panel_width - 2.0 * margin;
  const double available_height = size.height - hud_height - 2.0 * margin;
  const double world_width = std::max(world.width, 1e-3);
  const double world_height = std::max(world.height, 1e-3);
  layout.scale =
      std::max(1e-3, std::min(available_width / world_width, available_height / world_height));
  const double arena_width = world_width * layout.scale;
  const double arena_height = world_height * layout.scale;
  const double left = margin + (available_width - arena_width) / 2.0;
  const double top = hud_height + margin + (available_height - arena_height) / 2.0;
  layout.origin = cv::Point2d(left, top + arena_height);
  layout.arena = cv::Rect(px(left), px(top), px(arena_width), px(arena_height));
  return layout;
}

void FrameRenderer::update_chrome(const FrameInput& input, const FrameLayout& layout) {
  if (!chrome_valid_) {
    static_layer_.copyTo(chrome_);
    chrome_hud_.reset();
    chrome_tasks_.reset();
    chrome_valid_ = true;
  }
  std::string line = hud_line(input.hud);
  if (chrome_hud_ != line) {
    cv::Mat area = chrome_(layout.hud);
    static_layer_(layout.hud).copyTo(area);
    draw_hud(area, line, layout);
    chrome_hud_ = std::move(line);
  }
  if (chrome_tasks_ != input.tasks) {
    cv::Mat area = chrome_(layout.panel);
    static_layer_(layout.panel).copyTo(area);
    FrameLayout own = layout;  // the panel at its own pixels' origin
    own.panel -= layout.panel.tl();
    draw_task_panel(area, input, own);
    chrome_tasks_ = input.tasks;
  }
}

const cv::Mat& FrameRenderer::draw(const FrameInput& input) {
  check_input(input, options_);
  const FrameLayout layout = frame_layout(*input.world, options_.size);
  if (static_world_ != input.world || static_layer_.empty()) {
    static_layer_.create(options_.size, CV_8UC3);
    draw_static_layer(static_layer_, *input.world, layout);
    static_world_ = input.world;
    chrome_valid_ = false;
  }
  // The world's layers go on a fresh copy of the arena; everything around it comes from the
  // chrome (the static margins with the HUD and the task panel), redrawn only when they change.
  const cv::Rect arena = layout.arena & cv::Rect(cv::Point(0, 0), options_.size);
  frame_.create(options_.size, CV_8UC3);
  static_layer_(arena).copyTo(frame_(arena));
  if (options_.sonar) draw_sonar(frame_, input, layout, sonar_mask_);
  if (options_.camera) draw_camera(frame_, input, layout);
  draw_blocks(frame_, input, layout);
  if (options_.coalitions) draw_coalitions(frame_, input, layout);
  if (options_.messages) draw_messages(frame_, input, layout);
  draw_robots(frame_, input, layout);
  // The world stays inside its arena: whatever reached past it (long sensor wedges, labels at
  // the edge) is covered again by the chrome.
  update_chrome(input, layout);
  restore_outside(frame_, chrome_, layout.arena);
  return frame_;
}

cv::Mat draw_frame(const FrameInput& input, const DrawOptions& options) {
  FrameRenderer renderer(options);
  return renderer.draw(input).clone();
}

std::string capability_letters(const coord::CapabilitySet& caps,
                               std::span<const std::string> names) {
  static constexpr std::array<std::pair<std::string_view, char>, 4> kPaperLetters = {
      {{"blob_finder", 'B'}, {"sonar", 'S'}, {"prod_ac", 'a'}, {"prod_b", 'b'}}};
  std::string out;
  const std::size_t shown = std::min(names.size(), kLabelCapabilities);
  for (std::size_t i = 0; i < shown; ++i) {
    if (!caps.has(coord::Capability(static_cast<int>(i)))) {
      out += '-';
      continue;
    }
    char letter = names[i].empty() ? '?' : names[i].front();
    for (const auto& [name, paper_letter] : kPaperLetters) {
      if (names[i] == name) letter = paper_letter;
    }
    out += letter;
  }
  int more = 0;
  for (const coord::Capability c : caps.members()) {
    if (static_cast<std::size_t>(c.index) >= shown) ++more;
  }
  if (more > 0) {
    out += '+';
    out += std::to_string(more);
  }
  return out;
}

}  // namespace cobuild::render
