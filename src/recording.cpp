// PLACEHOLDER (render helper replaces): recording observer.
#include "cobuild/sim/recording.hpp"

#include <stdexcept>

namespace cobuild::sim {
bool recording_requested(const RecordOptions& o) {
  return !o.video_path.empty() || !o.frames_dir.empty();
}
std::unique_ptr<RunObserver> make_recorder(const RecordOptions&) {
  throw std::runtime_error("recording is not implemented yet");
}
}  // namespace cobuild::sim
