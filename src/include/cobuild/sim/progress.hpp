#pragma once
// Progress of a sweep on stderr: runs done of the total, runs per second, the time left, runs
// failed (not completed) so far. On a terminal one live line redrawn in place (a bar); else a
// plain line every few seconds, for logs and batch jobs.
#include <functional>
#include <ostream>
#include <string>

namespace cobuild::sim {

struct ProgressOptions {
  bool live = false;            // a terminal: redraw one line
  double line_every_s = 5.0;    // s between plain lines
  double redraw_every_s = 0.2;  // s between live redraws
  int bar_width = 24;           // characters
};

class Progress {
 public:
  // `done_before`: runs already done when this one starts (resume); `clock` gives seconds.
  Progress(std::ostream& out, long total, long done_before, ProgressOptions options,
           std::function<double()> clock);
  // One run finished; callers serialise.
  void run_done(bool completed);
  // The last line (live: ends the redrawn line).
  void finish();
  // "120/400 runs (30%), 3.2 runs/s, ETA 1m27s, 4 failed"
  std::string status() const;

 private:
  void show();

  std::ostream& out_;
  long total_;
  long done_before_;
  long done_ = 0;  // in this session
  long failed_ = 0;
  ProgressOptions options_;
  std::function<double()> clock_;
  double started_;
  double shown_;
  bool any_shown_ = false;
};

// "1h02m", "3m05s", "42s".
std::string duration_text(double seconds);

}  // namespace cobuild::sim
