#pragma once
// Progress of one long `cobuild run` on stderr: the step of the step budget, steps per second and
// the time left, like a sweep's (progress.hpp). A run that ends within `quiet_for_s` prints
// nothing: most runs take milliseconds.
#include <functional>
#include <ostream>

#include "cobuild/sim/progress.hpp"
#include "cobuild/sim/run.hpp"

namespace cobuild::sim {

class RunProgress final : public RunObserver {
 public:
  // `clock` gives seconds.
  RunProgress(std::ostream& out, ProgressOptions options, std::function<double()> clock,
              double quiet_for_s = 2.0);
  void on_start(const Scene& scene, const RunConfig& config,
                const physics::WorldSnapshot& initial) override;
  void on_step(const StepView& view) override;
  void on_end(const RunMetrics& metrics) override;

 private:
  void show(int step);

  std::ostream& out_;
  ProgressOptions options_;
  std::function<double()> clock_;
  double quiet_for_s_;
  int total_ = 0;
  double started_ = 0.0;
  double shown_ = 0.0;
  bool any_shown_ = false;
};

}  // namespace cobuild::sim
