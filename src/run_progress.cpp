#include "cobuild/sim/run_progress.hpp"

#include <cstdio>
#include <string>

namespace cobuild::sim {

RunProgress::RunProgress(std::ostream& out, ProgressOptions options, std::function<double()> clock,
                         double quiet_for_s)
    : out_(out), options_(options), clock_(std::move(clock)), quiet_for_s_(quiet_for_s) {}

void RunProgress::on_start(const Scene&, const RunConfig& config, const physics::WorldSnapshot&) {
  total_ = config.max_steps;
  started_ = clock_();
  shown_ = started_;
}

void RunProgress::show(int step) {
  const double elapsed = clock_() - started_;
  const double rate = elapsed > 0.0 ? step / elapsed : 0.0;
  const int percent = total_ > 0 ? 100 * step / total_ : 100;
  char buffer[128];
  std::snprintf(buffer, sizeof buffer, "step %d/%d (%d%%), %.1f steps/s, ETA %s", step, total_,
                percent, rate, rate > 0.0 ? duration_text((total_ - step) / rate).c_str() : "?");
  if (options_.live) {
    out_ << "\rrun: " << buffer << "\x1b[K" << std::flush;
  } else {
    out_ << "run: " << buffer << '\n' << std::flush;
  }
  any_shown_ = true;
}

void RunProgress::on_step(const StepView& view) {
  const double now = clock_();
  if (now - started_ < quiet_for_s_) return;
  const double every = options_.live ? options_.redraw_every_s : options_.line_every_s;
  if (any_shown_ && now - shown_ < every) return;
  shown_ = now;
  show(view.step);
}

void RunProgress::on_end(const RunMetrics&) {
  if (any_shown_ && options_.live) out_ << '\n' << std::flush;
}

}  // namespace cobuild::sim
