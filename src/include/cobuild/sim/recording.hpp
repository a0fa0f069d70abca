#pragma once
// Video, PNG frames and the timeline image of a run, as a RunObserver (implemented over render
// in the recorder module, cobuild_recorder.so, which make_recorder loads on first use: programs
// that do not record never load OpenCV or FFmpeg).
#include <filesystem>
#include <memory>
#include <string>

#include "cobuild/sim/run.hpp"

namespace cobuild::sim {

struct RecordOptions {
  std::string video_path;     // empty: no video (H.264 avc1 where it opens, mp4v otherwise)
  std::string frames_dir;     // empty: no PNG dump
  std::string timeline_path;  // empty: beside the video as NAME.timeline.png
  int width = 1280;           // px
  int height = 720;           // px
  double frames_per_sim_second = 2.0;  // frames sampled per simulated second
  double playback_speed = 0.0;         // simulated seconds per video second; 0: whole run <= 60 s
  bool draw_sonar = true;
  bool draw_camera = true;
  bool draw_messages = true;
  bool draw_coalitions = true;
  // Empty: H.264 'avc1' where it opens, else 'mp4v' (MPEG-4 part 2). "avc1" or "mp4v" forces
  // that codec only.
  std::string codec;
};

// The recorder's limits, checked when the flags are read (naming the flag) and by the recorder.
inline constexpr int kRecordMinWidth = 320;   // px, even
inline constexpr int kRecordMinHeight = 200;  // px, even
inline constexpr int kRecordMaxSide = 7680;   // px, even
inline constexpr double kRecordMaxFramesPerSimSecond = 240.0;

bool recording_requested(const RecordOptions& options);

// Where the timeline goes: timeline_path when given, else beside the video as NAME.timeline.png,
// else DIR/timeline.png in the frames directory; empty when nothing is recorded.
inline std::string timeline_path_of(const RecordOptions& options) {
  if (!options.timeline_path.empty()) return options.timeline_path;
  if (!options.video_path.empty()) {
    std::filesystem::path path(options.video_path);
    path.replace_extension(".timeline.png");
    return path.string();
  }
  if (!options.frames_dir.empty()) {
    return (std::filesystem::path(options.frames_dir) / "timeline.png").string();
  }
  return "";
}

// Throws std::runtime_error with a clear message when an output cannot be opened, or when the
// recorder module cannot be found or loaded (it names every place it looked). The module is
// looked for at $COBUILD_RECORDER_MODULE when set (only there), else next to the running
// program, in the installed layout beside it (../lib/cobuild), the configured install
// directory and the build tree.
std::unique_ptr<RunObserver> make_recorder(const RecordOptions& options);

// What the program and the recorder module must agree on to pass these types between them: the
// module refuses to load when its stamp differs (a module from another build).
std::string recorder_abi_stamp();

}  // namespace cobuild::sim
