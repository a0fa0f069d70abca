#include "grid_planner.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdlib>
#include <new>
#include <queue>
#include <utility>

#include <sys/mman.h>
#include <unistd.h>

namespace cobuild::physics::box2d {
namespace {
constexpr double kDiagonal = 1.4142135623730951;
constexpr int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
constexpr int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};

struct Open {
  float priority;
  int cell;
  // Ties by cell index keep the search order independent of the heap implementation.
  bool operator>(const Open& o) const {
    return priority > o.priority || (priority == o.priority && cell > o.cell);
  }
};
using OpenQueue = std::priority_queue<Open, std::vector<Open>, std::greater<Open>>;

// A large field's cells zeroed in one call: its pages are then made together, not one fault at a
// time as the search first touches each (a fifth of the time at 1000 robots was those faults).
constexpr std::size_t kPopulatedField = std::size_t{1} << 20;  // bytes

std::uint32_t* zeroed_cells(std::size_t cells) {
  const std::size_t bytes = std::max<std::size_t>(1, cells) * sizeof(std::uint32_t);
  auto* p = static_cast<std::uint32_t*>(std::calloc(1, bytes));
  if (p == nullptr) throw std::bad_alloc();
#ifdef MADV_POPULATE_WRITE
  if (bytes >= kPopulatedField) {
    const auto page = static_cast<std::uintptr_t>(sysconf(_SC_PAGESIZE));
    const auto start = reinterpret_cast<std::uintptr_t>(p);
    const std::uintptr_t first = (start + page - 1) / page * page;
    const std::uintptr_t last = (start + bytes) / page * page;
    // A hint: where the kernel declines, the pages come one fault at a time, zeroed all the same.
    if (last > first) madvise(reinterpret_cast<void*>(first), last - first, MADV_POPULATE_WRITE);
  }
#endif
  return p;
}
}  // namespace

template <typename Step>
void GridMap::for_each_step(int c, Step step) const {
  const int x = c % nx_;
  const int y = c / nx_;
  for (int k = 0; k < 8; ++k) {
    const int ax = x + kDx[k];
    const int ay = y + kDy[k];
    if (ax < 0 || ay < 0 || ax >= nx_ || ay >= ny_) continue;
    const int n = index(ax, ay);
    if (blocked_[n]) continue;
    if (k >= 4 && (blocked_[index(ax, y)] || blocked_[index(x, ay)])) continue;
    step(n, static_cast<float>(resolution_ * (k >= 4 ? kDiagonal : 1.0)));
  }
}

GridMap::GridMap(const WorldModel& model, double resolution, double inflation)
    : resolution_(resolution),
      inflation_(inflation),
      nx_(std::max(1, static_cast<int>(std::ceil(model.width / resolution)))),
      ny_(std::max(1, static_cast<int>(std::ceil(model.height / resolution)))),
      blocked_(static_cast<std::size_t>(nx_) * ny_, 0) {
  for (int y = 0; y < ny_; ++y) {
    for (int x = 0; x < nx_; ++x) {
      const Vec2 c = cell_centre(index(x, y));
      if (c.x < inflation || c.y < inflation || c.x > model.width - inflation ||
          c.y > model.height - inflation) {
        blocked_[index(x, y)] = 1;
      }
    }
  }
  for (const Rect& obstacle : model.obstacles)
    block_rect(obstacle, inflation);
}

int GridMap::cell_x(double x) const {
  return std::clamp(static_cast<int>(std::floor(x / resolution_)), 0, nx_ - 1);
}
int GridMap::cell_y(double y) const {
  return std::clamp(static_cast<int>(std::floor(y / resolution_)), 0, ny_ - 1);
}
Vec2 GridMap::cell_centre(int i) const {
  return Vec2{(i % nx_ + 0.5) * resolution_, (i / nx_ + 0.5) * resolution_};
}

const std::vector<std::uint8_t>& GridMap::steps() const {
  if (!steps_.empty()) return steps_;
  steps_.assign(blocked_.size(), 0);
  const auto on_border = [&](int x, int y) {
    std::uint8_t bits = 0;
    for (int k = 0; k < 8; ++k) {
      const int ax = x + kDx[k];
      const int ay = y + kDy[k];
      if (ax < 0 || ay < 0 || ax >= nx_ || ay >= ny_) continue;
      if (blocked_[index(ax, ay)]) continue;
      if (k >= 4 && (blocked_[index(ax, y)] || blocked_[index(x, ay)])) continue;
      bits = static_cast<std::uint8_t>(bits | (1u << k));
    }
    steps_[index(x, y)] = bits;
  };
  for (int y = 0; y < ny_; ++y) {
    if (y == 0 || y + 1 == ny_ || nx_ < 3) {
      for (int x = 0; x < nx_; ++x)
        on_border(x, y);
      continue;
    }
    // Inside the border every neighbour is on the map: the same rule without bounds checks.
    const char* down = &blocked_[index(0, y - 1)];
    const char* mid = &blocked_[index(0, y)];
    const char* up = &blocked_[index(0, y + 1)];
    std::uint8_t* out = &steps_[index(0, y)];
    on_border(0, y);
    for (int x = 1; x + 1 < nx_; ++x) {
      const unsigned right = mid[x + 1] == 0;
      const unsigned left = mid[x - 1] == 0;
      const unsigned above = up[x] == 0;
      const unsigned below = down[x] == 0;
      out[x] = static_cast<std::uint8_t>(
          right | left << 1 | above << 2 | below << 3 | (right & above & (up[x + 1] == 0)) << 4 |
          (right & below & (down[x + 1] == 0)) << 5 | (left & above & (up[x - 1] == 0)) << 6 |
          (left & below & (down[x - 1] == 0)) << 7);
    }
    on_border(nx_ - 1, y);
  }
  return steps_;
}

void GridMap::block_rect(const Rect& rect, double inflation) {
  steps_.clear();
  const int x0 = cell_x(rect.center.x - rect.half_extent.x - inflation);
  const int x1 = cell_x(rect.center.x + rect.half_extent.x + inflation);
  const int y0 = cell_y(rect.center.y - rect.half_extent.y - inflation);
  const int y1 = cell_y(rect.center.y + rect.half_extent.y + inflation);
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const Vec2 c = cell_centre(index(x, y));
      const double dx = std::max(0.0, std::abs(c.x - rect.center.x) - rect.half_extent.x);
      const double dy = std::max(0.0, std::abs(c.y - rect.center.y) - rect.half_extent.y);
      if (dx * dx + dy * dy < inflation * inflation) blocked_[index(x, y)] = 1;
    }
  }
}

void GridMap::block_disc(Vec2 centre, double radius) {
  block_rect(Rect{centre, {0.0, 0.0}}, radius);
}

bool GridMap::free_at(Vec2 p) const {
  if (p.x < 0 || p.y < 0 || p.x >= nx_ * resolution_ || p.y >= ny_ * resolution_) return false;
  return blocked_[index(cell_x(p.x), cell_y(p.y))] == 0;
}

int GridMap::nearest_free(int start) const {
  if (!blocked_[start]) return start;
  // Breadth-first ring search outwards.
  std::vector<char> seen(blocked_.size(), 0);
  std::queue<int> frontier;
  frontier.push(start);
  seen[start] = 1;
  while (!frontier.empty()) {
    const int c = frontier.front();
    frontier.pop();
    if (!blocked_[c]) return c;
    const int x = c % nx_;
    const int y = c / nx_;
    for (int k = 0; k < 4; ++k) {
      const int ax = x + kDx[k];
      const int ay = y + kDy[k];
      if (ax < 0 || ay < 0 || ax >= nx_ || ay >= ny_) continue;
      const int n = index(ax, ay);
      if (!seen[n]) {
        seen[n] = 1;
        frontier.push(n);
      }
    }
  }
  return -1;
}

bool GridMap::line_free(Vec2 a, Vec2 b) const {
  const double length = std::hypot(b.x - a.x, b.y - a.y);
  const int samples = std::max(1, static_cast<int>(std::ceil(length / (resolution_ * 0.5))));
  for (int i = 0; i <= samples; ++i) {
    const double t = static_cast<double>(i) / samples;
    if (!free_at(Vec2{a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)})) return false;
  }
  return true;
}

std::vector<float> GridMap::clearance_field() const {
  constexpr float kFar = 1e9f;
  const float straight = static_cast<float>(resolution_);
  const float diagonal = static_cast<float>(resolution_ * kDiagonal);
  std::vector<float> d(blocked_.size());
  for (std::size_t i = 0; i < d.size(); ++i)
    d[i] = blocked_[i] ? 0.0f : kFar;
  const auto relax = [&](int x, int y, int ax, int ay, float step) {
    if (ax < 0 || ay < 0 || ax >= nx_ || ay >= ny_) return;
    float& here = d[index(x, y)];
    here = std::min(here, d[index(ax, ay)] + step);
  };
  // Two raster passes of the chamfer mask: each cell takes the best of the neighbours already
  // swept (above and left, then below and right).
  for (int y = 0; y < ny_; ++y) {
    for (int x = 0; x < nx_; ++x) {
      relax(x, y, x - 1, y, straight);
      relax(x, y, x, y - 1, straight);
      relax(x, y, x - 1, y - 1, diagonal);
      relax(x, y, x + 1, y - 1, diagonal);
    }
  }
  for (int y = ny_ - 1; y >= 0; --y) {
    for (int x = nx_ - 1; x >= 0; --x) {
      relax(x, y, x + 1, y, straight);
      relax(x, y, x, y + 1, straight);
      relax(x, y, x + 1, y + 1, diagonal);
      relax(x, y, x - 1, y + 1, diagonal);
    }
  }
  return d;
}

bool GridMap::line_clear(Vec2 a, Vec2 b, const std::vector<float>& clearance, float need) const {
  const double length = std::hypot(b.x - a.x, b.y - a.y);
  const int samples = std::max(1, static_cast<int>(std::ceil(length / (resolution_ * 0.5))));
  for (int i = 0; i <= samples; ++i) {
    const double t = static_cast<double>(i) / samples;
    const Vec2 p{a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)};
    if (!free_at(p) || clearance[index(cell_x(p.x), cell_y(p.y))] < need) return false;
  }
  return true;
}

std::vector<Vec2> GridMap::shorten(const std::vector<Vec2>& cells,
                                   const std::vector<float>& clearance,
                                   const std::vector<int>& cell_of) const {
  // From each kept point jump to the farthest visible one.
  const bool keep_clearance = !clearance.empty();
  const float preferred = static_cast<float>(style_.clearance);
  // A straight line between two cells of a staircase crosses cells half a cell nearer a wall.
  const float slack = static_cast<float>(0.5 * resolution_);
  std::vector<Vec2> path{cells.front()};
  std::size_t i = 0;
  while (i + 1 < cells.size()) {
    std::size_t j = cells.size() - 1;
    while (j > i + 1) {
      if (!keep_clearance) {
        if (line_free(cells[i], cells[j])) break;
      } else {
        float need = preferred;
        for (std::size_t k = i; k <= j; ++k)
          need = std::min(need, cell_of[k] < 0 ? 0.0f : clearance[cell_of[k]]);
        if (line_clear(cells[i], cells[j], clearance, std::max(0.0f, need - slack))) break;
      }
      --j;
    }
    path.push_back(cells[j]);
    i = j;
  }
  return path;
}

float GridMap::step_cost(const std::vector<float>& clearance, int c, int n, float length) const {
  if (clearance.empty()) return length;
  // The mean clearance of the step's two cells; never cheaper than its length, so the
  // straight-line heuristics stay admissible.
  const float preferred = static_cast<float>(style_.clearance);
  const float near = 0.5f * (clearance[c] + clearance[n]);
  const float shortfall = std::max(0.0f, preferred - near) / preferred;
  return length * (1.0f + static_cast<float>(style_.clearance_weight) * shortfall);
}

void GridMap::attach_ends(std::vector<Vec2>& cells, std::vector<int>& cell_of, Vec2 from,
                          Vec2 to) const {
  cells.front() = free_at(from) ? from : cells.front();
  // A goal within the inflation (a pose beside a block or a robot: the margins are conservative)
  // is reached by a last straight leg from the nearest free cell.
  if (free_at(to)) {
    cells.back() = to;
  } else {
    cells.push_back(to);
    cell_of.push_back(-1);
  }
}

std::optional<std::vector<Vec2>> GridMap::plan(Vec2 from, Vec2 to) const {
  if (style_.turn_cost > 0.0) return plan_legs(from, to);
  const int start = nearest_free(index(cell_x(from.x), cell_y(from.y)));
  const int goal = nearest_free(index(cell_x(to.x), cell_y(to.y)));
  if (start < 0 || goal < 0) return std::nullopt;
  const bool keep_clearance = style_.clearance > 0.0 && style_.clearance_weight > 0.0;
  const std::vector<float> clearance = keep_clearance ? clearance_field() : std::vector<float>{};
  const Vec2 goal_centre = cell_centre(goal);
  const auto heuristic = [&](int c) {
    const Vec2 p = cell_centre(c);
    const double dx = std::abs(p.x - goal_centre.x);
    const double dy = std::abs(p.y - goal_centre.y);
    return static_cast<float>(std::max(dx, dy) + (kDiagonal - 1.0) * std::min(dx, dy));
  };
  std::vector<float> cost(blocked_.size(), -1.0f);
  std::vector<int> parent(blocked_.size(), -1);
  std::vector<char> closed(blocked_.size(), 0);
  OpenQueue open;
  cost[start] = 0.0f;
  open.push({heuristic(start), start});
  bool reached = false;
  while (!open.empty()) {
    const int c = open.top().cell;
    open.pop();
    if (closed[c]) continue;
    closed[c] = 1;
    if (c == goal) {
      reached = true;
      break;
    }
    for_each_step(c, [&](int n, float step) {
      if (closed[n]) return;
      const float g = cost[c] + step_cost(clearance, c, n, step);
      if (cost[n] < 0.0f || g < cost[n]) {
        cost[n] = g;
        parent[n] = c;
        open.push({g + heuristic(n), n});
      }
    });
  }
  if (!reached) return std::nullopt;
  std::vector<Vec2> cells;
  std::vector<int> cell_of;
  for (int c = goal; c != -1; c = parent[c]) {
    cells.push_back(cell_centre(c));
    cell_of.push_back(c);
  }
  std::reverse(cells.begin(), cells.end());
  std::reverse(cell_of.begin(), cell_of.end());
  attach_ends(cells, cell_of, from, to);
  return shorten(cells, clearance, cell_of);
}

std::optional<std::vector<Vec2>> GridMap::plan_legs(Vec2 from, Vec2 to,
                                                    const CanDrive& can_drive) const {
  const int start = nearest_free(index(cell_x(from.x), cell_y(from.y)));
  const int goal = nearest_free(index(cell_x(to.x), cell_y(to.y)));
  if (start < 0 || goal < 0) return std::nullopt;
  const bool keep_clearance = style_.clearance > 0.0 && style_.clearance_weight > 0.0;
  const std::vector<float> clearance = keep_clearance ? clearance_field() : std::vector<float>{};
  const float straight = static_cast<float>(resolution_);
  const float turn = static_cast<float>(std::max(0.0, style_.turn_cost));
  // Search states: a cell and the heading it was entered with (the first four of kDx, kDy);
  // turning costs `turn`, turning back twice that. Any heading at the start is free.
  const Vec2 goal_centre = cell_centre(goal);
  const auto heuristic = [&](int c) {
    const Vec2 p = cell_centre(c);
    return static_cast<float>(std::abs(p.x - goal_centre.x) + std::abs(p.y - goal_centre.y));
  };
  const std::size_t states = blocked_.size() * 4;
  std::vector<float> cost(states, -1.0f);
  std::vector<int> parent(states, -1);
  std::vector<char> closed(states, 0);
  OpenQueue open;
  for (int k = 0; k < 4; ++k) {
    cost[start * 4 + k] = 0.0f;
    open.push({heuristic(start), start * 4 + k});
  }
  int reached = -1;
  while (!open.empty()) {
    const int s = open.top().cell;
    open.pop();
    if (closed[s]) continue;
    closed[s] = 1;
    const int c = s / 4;
    const int heading = s % 4;
    if (c == goal) {
      reached = s;
      break;
    }
    for (int k = 0; k < 4; ++k) {
      const int ax = c % nx_ + kDx[k];
      const int ay = c / nx_ + kDy[k];
      if (ax < 0 || ay < 0 || ax >= nx_ || ay >= ny_) continue;
      const int n = index(ax, ay);
      const int t = n * 4 + k;
      if (blocked_[n] || closed[t]) continue;
      // The start cell is driven from as well as the cell a step reaches.
      const Vec2 axis{static_cast<double>(kDx[k]), static_cast<double>(kDy[k])};
      if (can_drive && (!can_drive(cell_centre(n), axis) || !can_drive(cell_centre(c), axis)))
        continue;
      // Headings 0/1 and 2/3 are opposite.
      const float turning = k == heading ? 0.0f : ((k ^ 1) == heading ? 2.0f * turn : turn);
      const float g = cost[s] + step_cost(clearance, c, n, straight) + turning;
      if (cost[t] < 0.0f || g < cost[t]) {
        cost[t] = g;
        parent[t] = s;
        open.push({g + heuristic(n), t});
      }
    }
  }
  if (reached < 0) return std::nullopt;
  std::vector<int> chain;  // start to goal
  for (int s = reached; s != -1; s = parent[s])
    chain.push_back(s);
  std::reverse(chain.begin(), chain.end());
  // Keep the two ends and the cells where the heading changes: the corners of the legs.
  std::vector<Vec2> points{cell_centre(chain.front() / 4)};
  std::vector<int> cell_of{chain.front() / 4};
  for (std::size_t i = 1; i + 1 < chain.size(); ++i) {
    if (chain[i + 1] % 4 == chain[i] % 4) continue;
    points.push_back(cell_centre(chain[i] / 4));
    cell_of.push_back(chain[i] / 4);
  }
  points.push_back(cell_centre(chain.back() / 4));
  cell_of.push_back(chain.back() / 4);
  attach_ends(points, cell_of, from, to);
  return points;
}

std::vector<float> GridMap::distance_field(Vec2 target) const {
  return GrowingField(*this, target).finish();
}

// Dijkstra with Dial's buckets, one straight step wide: a step to a neighbour lands in a later
// bucket, so the cells of one bucket cannot shorten each other's paths and are settled in any
// order, with the same distances a heap gives. No step is longer than two buckets' width, so four
// buckets go round. (A rounding that lands a step in the bucket being settled just puts the cell
// back in it, to be settled again.) Every cell is settled again whenever its distance falls, so
// the distances are the one fixed point of dist[n] = min(dist[c] + step) over the steps in,
// whatever the order (float sums included). A cell's final distance is set while the bucket of
// its predecessor's is settled, no later than its own bucket: once the buckets up to that of a
// cell's distance so far are settled, its distance is final.
GrowingField::GrowingField(const GridMap& map, Vec2 target)
    : map_(&map),
      cells_(map.blocked_.size()),
      dist_(zeroed_cells(cells_)),
      per_bucket_(1.0f / static_cast<float>(map.resolution_)) {
  const int goal = map.nearest_free(map.index(map.cell_x(target.x), map.cell_y(target.y)));
  if (goal < 0) return;
  dist_[static_cast<std::size_t>(goal)] = encode(0.0f);
  ring_[0].push_back({0.0f, goal});
  pending_ = 1;
}

void GrowingField::Free::operator()(std::uint32_t* p) const {
  std::free(p);
}

std::uint32_t GrowingField::encode(float d) {
  return ~std::bit_cast<std::uint32_t>(d);
}

float GrowingField::decode(std::uint32_t e) {
  return e == 0 ? -1.0f : std::bit_cast<float>(~e);
}

bool GrowingField::final_at(int cell) const {
  if (pending_ == 0) return true;
  const std::uint32_t e = dist_[static_cast<std::size_t>(cell)];
  return e != 0 && bucket_ > static_cast<std::size_t>(decode(e) * per_bucket_);
}

void GrowingField::settle_bucket() {
  const std::vector<std::uint8_t>& allowed = map_->steps();
  const float straight = static_cast<float>(map_->resolution_);
  const float diagonal = static_cast<float>(map_->resolution_ * kDiagonal);
  const float lengths[8] = {straight, straight, straight, straight,
                            diagonal, diagonal, diagonal, diagonal};
  int offsets[8];
  for (int k = 0; k < 8; ++k)
    offsets[k] = kDy[k] * map_->nx_ + kDx[k];
  std::uint32_t* dist = dist_.get();
  std::vector<std::pair<float, int>>& settling = ring_[bucket_ % kRing];
  for (std::size_t i = 0; i < settling.size(); ++i) {
    const float d = settling[i].first;
    const int c = settling[i].second;
    --pending_;
    if (encode(d) < dist[c]) continue;  // since reached by a shorter path
    for (unsigned mask = allowed[static_cast<std::size_t>(c)]; mask != 0; mask &= mask - 1) {
      const int k = std::countr_zero(mask);
      const int n = c + offsets[k];
      const float nd = d + lengths[k];
      const std::uint32_t e = encode(nd);
      if (e > dist[n]) {
        dist[n] = e;
        const std::size_t later = std::max(bucket_, static_cast<std::size_t>(nd * per_bucket_));
        ring_[later % kRing].push_back({nd, n});
        ++pending_;
      }
    }
  }
  settling.clear();
  ++bucket_;
}

double GrowingField::length(Vec2 from) {
  return length_at(map_->free_cell(from));
}

double GrowingField::length_at(int cell) {
  if (cell < 0) return -1.0;
  while (!final_at(cell))
    settle_bucket();
  return decode(dist_[static_cast<std::size_t>(cell)]);
}

std::vector<float> GrowingField::finish() {
  while (pending_ > 0)
    settle_bucket();
  std::vector<float> field(cells_);
  for (std::size_t i = 0; i < cells_; ++i)
    field[i] = decode(dist_[i]);
  return field;
}

double GridMap::field_length(const std::vector<float>& field, Vec2 from) const {
  return field_at(field, free_cell(from));
}

int GridMap::free_cell(Vec2 from) const {
  return nearest_free(index(cell_x(from.x), cell_y(from.y)));
}

}  // namespace cobuild::physics::box2d
