// The catalogue's entries (see bad_input_cases.hpp): the scene's text, its physical ranges, and the
// flags and output names.
#include "bad_input_cases.hpp"

#include <fstream>
#include <sstream>

namespace cobuild::test {
namespace {

const std::string kTooDeep = "nested at most 32 levels deep";
const std::string kNotAscii = "toml: expected ASCII outside strings and comments";
const std::string kMalformed = "toml: malformed TOML";

std::string small_scene() {
  std::ifstream file(COBUILD_SOURCE_DIR "/scenes/small.toml", std::ios::binary);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

BadInput generated(std::string name, std::function<std::string()> text, std::string message,
                   std::string located = "") {
  BadInput c;
  c.name = std::move(name);
  c.generate = std::move(text);
  c.message = std::move(message);
  c.located = std::move(located);
  return c;
}

BadInput data_file(std::string file, std::string message, std::string located) {
  BadInput c;
  c.name = file.substr(0, file.find('.'));
  c.data_file = std::move(file);
  c.message = std::move(message);
  c.located = std::move(located);
  return c;
}

BadInput own_scene(std::string name, std::string args, std::string message) {
  BadInput c = flags(std::move(name), std::move(args), std::move(message), 1);
  c.no_scene = true;
  return c;
}

}  // namespace

std::vector<BadInput> scene_text_inputs() {
  const std::string deep_header = std::string("[") + repeated("a.", 30780) + "a]";
  const std::string deep_keys = repeated("a.", 30780) + "a = 1";
  return {
      // toml++ 3.3.0 recursed once per level: these overflowed its stack (segfault).
      append("deep_table_headers", std::string("\n") + deep_header + "\n", "[a.a.a", kTooDeep),
      append("deep_dotted_keys", std::string("\n") + deep_keys + "\n", "a.a.a", kTooDeep),
      append("deep_arrays", std::string("\nx = ") + repeated("[", 40) + repeated("]", 40) + "\n",
             "x = [[[", kTooDeep),
      append("deep_inline_tables",
             std::string("\nx = ") + repeated("{a = ", 40) + std::string("1") + repeated("}", 40) +
                 "\n",
             "x = {a", kTooDeep),
      append("deep_array_of_tables", std::string("\n[[") + repeated("b.", 40) + "b]]\n", "[[b.b",
             kTooDeep),
      data_file("nesting_33.toml", kTooDeep, "[agent.a.b"),
      // Non-ASCII outside strings was undefined behaviour in toml++ (is_non_ascii_...).
      edit("degree_sign", "radius = 0.25", "radius = 0.25\xC2\xB0",
           "(TOML keys, numbers and punctuation), got '\xC2\xB0'; put units and notes in a # "
           "comment"),
      edit("cyrillic_key", "mass = 9.0", "m\xD0\xB0ss = 9.0", kNotAscii),
      edit("nbsp_whitespace", "wheel_base = 0.33",
           "wheel_base =\xC2\xA0"
           "0.33",
           kNotAscii),
      edit("cjk_value", "order = 0", "order = \xE3\x80\x87", kNotAscii),
      append("non_ascii_header", "\n[\xC3\xA9t\xC3\xA9]\n", "[\xC3\xA9", kNotAscii),
      data_file("cone_degrees.toml", kNotAscii, "cone = 15"),
      // Not UTF-8 at all.
      edit("latin1_string", "name = \"small\"", "name = \"sm\xE4ll\"",
           "toml: expected UTF-8 text, got the byte 0xE4"),
      edit("overlong_utf8_comment", "# m\n", "# m \xC0\xAF\n",
           "expected UTF-8 text, got the byte 0xC0"),
      edit("surrogate_utf8", "name = \"small\"", "name = \"\xED\xA0\x80\"",
           "expected UTF-8 text, got the byte 0xED"),
      edit("truncated_utf8", "name = \"small\"", "name = \"small\xE2\x82\"", "expected UTF-8 text"),
      // TOML's own errors, from toml++.
      append("double_equals", "\nx = = 1\n", "x = = 1", kMalformed),
      edit("unterminated_string", "name = \"small\"", "name = \"small", kMalformed),
      edit("redefined_key", "name = \"small\"", "name = \"small\"\nname = \"again\"", kMalformed,
           "name = \"again\""),
      append("control_character",
             std::string("\nx = \"a\x01"
                         "b\"\n"),
             "x = \"a", kMalformed),
      generated(
          "nul_bytes", [] { return std::string("name = \"x\"\n\0\0\0", 14); }, kMalformed),
      generated(
          "empty_file", [] { return std::string(); },
          "name: missing required field 'name' at the top level"),
      generated(
          "five_mebibytes",
          [] { return small_scene() + std::string("#") + std::string(5u << 20, 'x') + "\n"; },
          "the scene file is larger than 4194304 bytes"),
      own_scene("dev_zero", "run /dev/zero",
                "/dev/zero: the scene file is larger than 4194304 bytes"),
      own_scene("a_directory", "run " COBUILD_SOURCE_DIR "/scenes", "is a directory"),
      own_scene("missing_file", "run /nonexistent/scene.toml", "cannot open the scene file"),
      // Keys and types.
      edit("typo_key", "mass = 9.0", "mas = 9.0", "robot_kind[0].mas: unknown key 'mas'"),
      edit("string_for_number", "radius = 0.25", "radius = \"big\"",
           "robot_kind[0].radius: expected a number"),
  };
}

std::vector<BadInput> physical_range_inputs() {
  const std::string size = "expected a number in [0.001, 1000]";
  return {
      // Each of these reached a Box2D assertion (b2_body.cpp ResetMassData, b2_dynamic_tree.h).
      edit("robot_mass_1e39", "mass = 9.0", "mass = 1e39",
           "robot_kind[0].mass: expected a number in [0.001, 1000000], got 1e+39"),
      edit("robot_radius_1e-20", "radius = 0.25", "radius = 1e-20",
           "robot_kind[0].radius: " + size),
      edit("robot_radius_huge", "radius = 0.25", "radius = 1e30", "robot_kind[0].radius: " + size),
      append("step_duration_1e38", "\n[world]\nstep_duration = 1e38\nphysics_dt = 1e38\n",
             "step_duration = 1e38", "world.step_duration: expected a number in [1e-04, 3600]"),
      append("physics_dt_tiny", "\n[world]\nphysics_dt = 1e-30\n", "physics_dt = 1e-30",
             "world.physics_dt: expected a number in [1e-04, 1]"),
      edit("wheel_speed_huge", "max_wheel_speed = 0.6", "max_wheel_speed = 1e30",
           "robot_kind[0].max_wheel_speed: expected a number in (0, 100]"),
      edit("wheel_force_zero", "max_wheel_force = 25.0", "max_wheel_force = 0",
           "robot_kind[0].max_wheel_force: expected a number in (0, 10000000]"),
      edit("wheel_base_tiny", "wheel_base = 0.33", "wheel_base = 1e-9",
           "robot_kind[0].wheel_base: " + size),
      edit("block_mass_1e39", "mass = 15.0", "mass = 1e39", "block_kind.B.mass: expected a number"),
      edit("block_half_extent_tiny", "half_extent = [0.4, 0.4]", "half_extent = [1e-20, 0.4]",
           "block_kind.B.half_extent[0]: " + size),
      edit("block_friction_huge", "friction = 0.5", "friction = 1e30",
           "block_kind.B.friction: expected a number in [0, 100]"),
      edit("obstacle_sliver", "half_extent = [0.15, 1.1]", "half_extent = [0.15, 1e-30]",
           "obstacle[0].half_extent[1]: " + size),
      append("sonar_zero_range", "\n[robot_kind.sonar]\nmax_range = 1e-9\n", "max_range = 1e-9",
             "robot_kind[0].sonar.max_range: " + size),
      append("camera_noise_huge", "\n[robot_kind.camera]\nnoise_px = 1e300\n", "noise_px = 1e300",
             "robot_kind[0].camera.noise_px: expected a number in [0, 8192]"),
      append("robot_speed_huge", "\n[world]\nrobot_speed = 1e300\n", "robot_speed = 1e300",
             "world.robot_speed: expected a number in (0, 100]"),
      append("sensor_range_inf", "\n[world]\nsensor_range = inf\n", "sensor_range = inf",
             "world.sensor_range: expected a finite number"),
      append("push_speed_nan", "\n[world]\npush_speed = nan\n", "push_speed = nan",
             "world.push_speed: expected a finite number"),
      append("search_time_negative", "\n[world]\nblock_search_time = -1\n", "block_search_time",
             "world.block_search_time: expected a number in [0, 1000000]"),
      edit("heading_nan", "start = [3.0, 2.0, 0.0]", "start = [3.0, 2.0, nan]",
           "robot[0].start[2]: expected a finite number"),
      edit("slot_entry_huge", "order = 0", "entry = [1e300, 1e300]\norder = 0",
           "site.slot[0].entry[0]: expected a number in [-1000, 1000]"),
      edit("site_tolerance_huge", "tolerance = 0.25", "tolerance = 1e300",
           "site.tolerance: expected a number in (0, 1000]"),
      append("agent_cost_huge", "\n[agent]\nexchange_cost = 1e300\n", "exchange_cost",
             "agent.exchange_cost: expected a number in [0, 1000000000]"),
      edit("max_steps_above_cap", "max_steps = 100", "max_steps = 100001",
           "run.max_steps: expected an integer in 1..100000"),
      // Run-setup values the run used to find, with no file or line, or blaming a flag not given.
      append("fail_step_zero", "\n[faults]\nfail_step = 0\n", "fail_step = 0",
             "faults.fail_step: expected an integer in 1..100000, got 0"),
      append("fail_step_beyond_the_run", "\n[faults]\nfailures = 1\nfail_step = 150\n",
             "fail_step = 150", "faults.fail_step: expected a step within the run's 100 steps"),
      append("fail_step_beyond_max_steps_flag", "\n[faults]\nfailures = 1\nfail_step = 90\n", "",
             "--max-steps: expected at least the crash step 90 (faults.fail_step, ",
             "run {scene} --max-steps 50", 2),
      append("failures_beyond_the_team", "\n[faults]\nfailures = 4\n", "failures = 4",
             "faults.failures: expected at most the team's 3 robots"),
  };
}

std::vector<BadInput> flag_inputs() {
  const std::string sweep = "sweep {scene} --out {dir} --quiet ";
  return {
      flags("max_steps_above_the_scene_cap", "run {scene} --max-steps 10000000",
            "--max-steps: expected a whole number in [1, 100000]"),
      flags("fail_step_above_the_cap", "run {scene} --fail-step 100001", "--fail-step"),
      flags("fail_step_beyond_the_run_flag", "run {scene} --failures 1 --fail-step 150",
            "--fail-step: expected a step within the run's 100 steps"),
      flags("failures_beyond_the_team_flag", "run {scene} --failures 4",
            "--failures: expected at most 3"),
      flags("width_17", "run {scene} --width 17", "--width: expected an even number of pixels"),
      flags("width_odd", "run {scene} --width 641", "--width: expected an even number of pixels"),
      flags("height_huge", "run {scene} --height 99999", "--height: expected an even number"),
      flags("fps_1000", "run {scene} --fps 1000", "--fps: expected frames per simulated second"),
      flags("fps_zero", "run {scene} --fps 0", "--fps"),
      flags("codec_h264x", "run {scene} --codec h264x", "--codec: expected avc1 (H.264) or mp4v"),
      flags("speed_negative", "run {scene} --speed -1", "--speed: expected a non-negative number"),
      flags("timeline_xyz", "run {scene} --timeline t.xyz",
            "--timeline: expected a file name ending in .png"),
      flags("timeline_only_extension", "run {scene} --timeline .png", "--timeline"),
      flags("video_avi", "run {scene} --video x.avi",
            "--video: expected a file name ending in .mp4"),
      flags("video_empty", "run {scene} --video ''", "--video: expected a file name, got ''"),
      flags("video_folder", "run {scene} --video out/",
            "--video: expected a file name, got the folder"),
      flags("trace_empty", "run {scene} --trace ''", "--trace: expected a file name, got ''"),
      flags("log_empty", "run {scene} --log ''", "--log: expected a file name, got ''"),
      flags("frames_empty", "run {scene} --frames ''", "--frames: expected a folder name"),
      flags("loss_above_one", "run {scene} --loss 2", "--loss: expected a probability in [0, 1]"),
      flags("seed_negative", "run {scene} --seed -1", "--seed"),
      flags("seed_beyond_64_bits", "run {scene} --seed 18446744073709551616", "--seed"),
      flags("set_non_ascii", "run {scene} --set 'world.robot_speed=1\xC2\xB0'",
            "--set world.robot_speed=1\xC2\xB0: expected ASCII outside strings"),
      flags("set_deep",
            std::string("run {scene} --set 'world.robot_speed=") + repeated("[", 40) +
                repeated("]", 40) + "'",
            kTooDeep),
      flags("set_out_of_range", "run {scene} --set world.robot_speed=1e300",
            "world.robot_speed: expected a number in (0, 100]"),
      // A --set value the run setup finds wrong names the flag, not line 1 of the scene (its
      // value was parsed from the flag's text).
      flags("set_fail_step_beyond_the_run",
            "run {scene} --set faults.failures=1 --set faults.fail_step=150",
            "--set faults.fail_step=150: faults.fail_step: expected a step within the run's 100 "
            "steps when 1 robot(s) are to fail, got 150"),
      flags("set_faults_table_beyond_the_run",
            "run {scene} --set 'faults={failures = 1, fail_step = 150}'",
            "--set faults={failures = 1, fail_step = 150}: faults.fail_step: expected a step "
            "within the run's 100 steps"),
      append("set_max_steps_below_the_crash", "\n[faults]\nfailures = 1\nfail_step = 60\n", "",
             "--set run.max_steps=50: run.max_steps: expected at least the crash step 60 "
             "(faults.fail_step, ",
             "run {scene} --set run.max_steps=50", 2),
      flags("set_fail_step_beyond_max_steps_flag",
            "run {scene} --set faults.failures=1 --set faults.fail_step=90 --max-steps 50",
            "--set faults.fail_step=90: faults.fail_step: expected a step within the run's 50 "
            "steps"),
      flags("sweep_set_fail_step_beyond_the_run",
            sweep + "--failures 1 --set faults.fail_step=150 --runs 1",
            "--set faults.fail_step=150: faults.fail_step: expected a step within the run's 100 "
            "steps"),
      flags("newline_in_a_value", "run {scene} --backend 'kine\nmatic'",
            "--backend: expected kinematic or box2d, got 'kine\\nmatic'"),
      flags("control_character_in_a_value", "run {scene} --codec 'a\tb'",
            "--codec: expected avc1 (H.264) or mp4v (MPEG-4 part 2), got 'a\\x09b'"),
      flags("unknown_backend", "run {scene} --backend ode",
            "--backend: expected kinematic or box2d"),
      flags("seed_base_wraps", sweep + "--seed-base 18446744073709551615 --runs 2",
            "--seed-base: expected at most 18446744073709551614"),
      flags("sweep_out_empty", "sweep {scene} --out '' --quiet", "--out: expected a folder name"),
      flags("sweep_width_17", sweep + "--width 17", "--width: expected an even number of pixels"),
      flags("sweep_videos_empty", sweep + "--videos '' --videos-of all", "--videos"),
      // Outputs that cannot be written: exit 1, before the run.
      flags("trace_unwritable", "run {scene} --trace /dev/null/sub/t.txt",
            "--trace: cannot create directory", 1),
      flags("log_unwritable", "run {scene} --log /dev/null/sub/l.csv", "--log", 1),
  };
}

}  // namespace cobuild::test
