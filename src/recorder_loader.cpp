// make_recorder(): finds the recorder module (cobuild_recorder.so), checks it was built with this
// program's types, and asks it for a recorder. The module stays loaded until the program ends:
// the recorders it made run its code.
#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include "cobuild/sim/recording.hpp"
#include "recorder_module.hpp"

namespace cobuild::sim {

namespace {

std::vector<std::string> module_candidates() {
  if (const char* chosen = std::getenv("COBUILD_RECORDER_MODULE");
      chosen != nullptr && *chosen != '\0') {
    return {chosen};
  }
  std::vector<std::string> dirs;
  std::error_code error;
  const std::filesystem::path program = std::filesystem::read_symlink("/proc/self/exe", error);
  if (!error) {
    dirs.push_back(program.parent_path().string());
    dirs.push_back(
        (program.parent_path() / COBUILD_RECORDER_FROM_BINDIR).lexically_normal().string());
  }
  dirs.push_back(COBUILD_RECORDER_INSTALLED);
  dirs.push_back(COBUILD_RECORDER_BUILT);
  std::vector<std::string> candidates;
  for (const std::string& dir : dirs) {
    const std::string path = (std::filesystem::path(dir) / COBUILD_RECORDER_FILE).string();
    bool seen = false;
    for (const std::string& earlier : candidates)
      seen = seen || earlier == path;
    if (!seen) candidates.push_back(path);
  }
  return candidates;
}

// The first candidate that exists and loads; every failure is kept for the message.
RecorderFactory load_factory() {
  std::string tried;
  auto note = [&tried](const std::string& path, const std::string& why) {
    tried += (tried.empty() ? " " : "; ") + path + ": " + why;
  };
  for (const std::string& path : module_candidates()) {
    std::error_code error;
    if (!std::filesystem::exists(path, error)) {
      note(path, "not there");
      continue;
    }
    void* module = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (module == nullptr) {
      const char* why = dlerror();
      note(path, why != nullptr ? why : "dlopen fails");
      continue;
    }
    const auto stamp = reinterpret_cast<RecorderAbiStamp>(dlsym(module, kRecorderAbiSymbol));
    const auto factory = reinterpret_cast<RecorderFactory>(dlsym(module, kRecorderFactorySymbol));
    if (stamp == nullptr || factory == nullptr) {
      note(path, "not a cobuild recorder module");
      dlclose(module);
      continue;
    }
    if (stamp() != recorder_abi_stamp()) {
      note(path, std::string("built with other types (") + stamp() + ", this program " +
                     recorder_abi_stamp() + ")");
      dlclose(module);
      continue;
    }
    return factory;
  }
  throw std::runtime_error("recording needs cobuild's recorder module " +
                           std::string(COBUILD_RECORDER_FILE) + "; tried:" + tried);
}

}  // namespace

bool recording_requested(const RecordOptions& options) {
  return !options.video_path.empty() || !options.frames_dir.empty() ||
         !options.timeline_path.empty();
}

std::string recorder_abi_stamp() {
  return detail_recorder_abi_stamp();
}

std::unique_ptr<RunObserver> make_recorder(const RecordOptions& options) {
  static std::mutex mutex;
  static RecorderFactory factory = nullptr;
  {
    const std::lock_guard lock(mutex);
    if (factory == nullptr) factory = load_factory();  // a failure is retried by the next call
  }
  return std::unique_ptr<RunObserver>(factory(options));
}

}  // namespace cobuild::sim
