// The recorder module's entry points (see recorder_module.hpp): loaded by make_recorder() when a
// run records, so only then are OpenCV, FFmpeg and libpng loaded.
#include <string>

#include "cobuild/sim/render_recorder.hpp"
#include "recorder_module.hpp"

extern "C" {

__attribute__((visibility("default"))) const char* cobuild_recorder_abi() {
  static const std::string stamp = cobuild::sim::detail_recorder_abi_stamp();
  return stamp.c_str();
}

// Throws what make_render_recorder throws; the caller owns the recorder.
__attribute__((visibility("default"))) cobuild::sim::RunObserver* cobuild_recorder_make(
    const cobuild::sim::RecordOptions& options) {
  return cobuild::sim::make_render_recorder(options).release();
}
}
