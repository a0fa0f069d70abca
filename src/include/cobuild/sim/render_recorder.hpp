#pragma once
// The recorder linked in (library cobuild::recording, which brings render: OpenCV core and
// imgproc, FFmpeg, libpng). make_recorder() in recording.hpp reaches the same recorder through
// the module loaded on demand; link this only to record in-process without the module.
#include <memory>

#include "cobuild/sim/recording.hpp"

namespace cobuild::sim {

// Throws std::runtime_error with a clear message when an option is out of range or an output
// cannot be opened.
std::unique_ptr<RunObserver> make_render_recorder(const RecordOptions& options);

}  // namespace cobuild::sim
