#include "cobuild/sim/progress.hpp"

#include <cmath>
#include <cstdio>

namespace cobuild::sim {

std::string duration_text(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  char buffer[48];
  if (s >= 3600) {
    std::snprintf(buffer, sizeof buffer, "%ldh%02ldm", s / 3600, (s / 60) % 60);
  } else if (s >= 60) {
    std::snprintf(buffer, sizeof buffer, "%ldm%02lds", s / 60, s % 60);
  } else {
    std::snprintf(buffer, sizeof buffer, "%lds", s);
  }
  return buffer;
}

Progress::Progress(std::ostream& out, long total, long done_before, ProgressOptions options,
                   std::function<double()> clock)
    : out_(out),
      total_(total),
      done_before_(done_before),
      options_(options),
      clock_(std::move(clock)),
      started_(clock_()),
      shown_(started_) {}

std::string Progress::status() const {
  const long done = done_before_ + done_;
  const double elapsed = clock_() - started_;
  const double rate = elapsed > 0.0 ? static_cast<double>(done_) / elapsed : 0.0;
  char buffer[160];
  const int percent = total_ > 0 ? static_cast<int>(100 * done / total_) : 100;
  std::snprintf(buffer, sizeof buffer, "%ld/%ld runs (%d%%), %.1f runs/s, ETA %s, %ld failed", done,
                total_, percent, rate,
                rate > 0.0 ? duration_text(static_cast<double>(total_ - done) / rate).c_str() : "?",
                failed_);
  return buffer;
}

void Progress::show() {
  if (options_.live) {
    const long done = done_before_ + done_;
    const int filled =
        total_ > 0 ? static_cast<int>(static_cast<long>(options_.bar_width) * done / total_) : 0;
    out_ << "\r[" << std::string(static_cast<std::size_t>(filled), '#')
         << std::string(static_cast<std::size_t>(options_.bar_width - filled), '.') << "] "
         << status() << "\x1b[K" << std::flush;
  } else {
    out_ << "sweep: " << status() << '\n' << std::flush;
  }
  any_shown_ = true;
}

void Progress::run_done(bool completed) {
  ++done_;
  failed_ += completed ? 0 : 1;
  const double now = clock_();
  const double every = options_.live ? options_.redraw_every_s : options_.line_every_s;
  if (now - shown_ >= every) {
    shown_ = now;
    show();
  }
}

void Progress::finish() {
  show();
  if (options_.live) out_ << '\n' << std::flush;
}

}  // namespace cobuild::sim
