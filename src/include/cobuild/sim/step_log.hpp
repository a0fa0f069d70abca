#pragma once
// The per-step record of a run (`cobuild run --log FILE`): CSV, one row per robot per step, every
// column a plain number or word so `pandas.read_csv(FILE)` reads it in one call. The columns are
// documented in docs/step_log.md.
#include <memory>
#include <string>
#include <vector>

#include "cobuild/sim/run.hpp"

namespace cobuild::sim {

// Creates the folders above `path` when missing and opens it; throws std::runtime_error naming
// the file when it cannot. A write that fails later is thrown from on_end().
std::unique_ptr<RunObserver> make_step_log(const std::string& path);

// The fixed columns, in file order; one belief_<task id> column per task follows them.
std::vector<std::string> step_log_columns();

// Several observers as one: each sees every call, in the order added. Sub-step samples (only the
// recorder takes them) go to the first observer that wants them.
class ObserverFanOut final : public RunObserver {
 public:
  void add(RunObserver* observer) {
    if (observer != nullptr) observers_.push_back(observer);
  }
  bool empty() const { return observers_.empty(); }
  void on_start(const Scene& scene, const RunConfig& config,
                const physics::WorldSnapshot& initial) override {
    for (RunObserver* observer : observers_)
      observer->on_start(scene, config, initial);
  }
  physics::SubstepSink* substep_sink() override {
    for (RunObserver* observer : observers_) {
      if (physics::SubstepSink* sink = observer->substep_sink()) return sink;
    }
    return nullptr;
  }
  void on_step(const StepView& view) override {
    for (RunObserver* observer : observers_)
      observer->on_step(view);
  }
  void on_end(const RunMetrics& metrics) override {
    for (RunObserver* observer : observers_)
      observer->on_end(metrics);
  }

 private:
  std::vector<RunObserver*> observers_;
};

}  // namespace cobuild::sim
