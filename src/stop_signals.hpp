#pragma once
// SIGINT and SIGTERM ask a run or a sweep to stop after the work in progress, so that its outputs
// are finished (a video gets its index, a sweep its rows); a second signal kills at once
// (SA_RESETHAND). The previous handlers come back when the StopSignals goes.
#include <atomic>
#include <csignal>

namespace cobuild::sim::cli {

class StopSignals {
 public:
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

  // True once a signal came; what the run loop polls.
  const std::atomic<bool>* flag() const;
  bool stopped() const { return flag()->load(); }
  int signal() const;  // SIGINT or SIGTERM; 0 before either
  const char* signal_name() const { return signal() == SIGTERM ? "SIGTERM" : "SIGINT"; }
  int exit_code() const { return 128 + signal(); }  // the shell's 130 or 143

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

}  // namespace cobuild::sim::cli
