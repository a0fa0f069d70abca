#pragma once
// Video, PNG frames and the timeline image of a run, as a RunObserver (implemented over render).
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
  // Empty: H.264 'avc1' where it opens, else 'mp4v'. A fourcc ("mp4v") forces that codec only;
  // mp4v encodes several times faster than OpenCV's H.264 (which runs x264's medium preset).
  std::string codec;
};

bool recording_requested(const RecordOptions& options);

// Throws std::runtime_error with a clear message when an output cannot be opened.
std::unique_ptr<RunObserver> make_recorder(const RecordOptions& options);

}  // namespace cobuild::sim
