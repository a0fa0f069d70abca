// The per-step CSV of `cobuild run --log` (docs/step_log.md). It only reads the StepView.
#include "cobuild/sim/step_log.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "cobuild/coord/agent.hpp"
#include "cobuild/coord/message.hpp"

namespace cobuild::sim {

namespace {

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6f", value);
  return text;
}

// Ids joined by ';' (a CSV reader keeps it one field); empty for none.
std::string id_list(const std::vector<coord::RobotId>& ids) {
  std::string out;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if (i > 0) out += ';';
    out += std::to_string(ids[i]);
  }
  return out;
}

// Message counts of one robot in one step.
struct Traffic {
  int sent = 0;       // messages it sent in this step's decide
  int delivered = 0;  // deliveries of its messages (sent the step before) in this step's medium
  int lost = 0;       // ... that the radio lost
  int received = 0;   // deliveries to it in this step's medium
  int missed = 0;     // ... that the radio lost
};

std::vector<Traffic> traffic_of(const StepView& view, std::size_t robots) {
  std::vector<Traffic> traffic(robots);
  auto at = [&](coord::RobotId id) -> Traffic* {
    return id >= 0 && static_cast<std::size_t>(id) < robots ? &traffic[static_cast<std::size_t>(id)]
                                                            : nullptr;
  };
  for (const coord::Message& message : view.sent) {
    if (Traffic* t = at(message.sender)) ++t->sent;
  }
  for (const Reception& reception : view.receptions) {
    const coord::Message* message = carried_message(view, reception);
    if (message == nullptr) continue;
    if (Traffic* t = at(message->sender)) ++(reception.delivered ? t->delivered : t->lost);
    if (Traffic* t = at(reception.receiver)) ++(reception.delivered ? t->received : t->missed);
  }
  return traffic;
}

class StepLog final : public RunObserver {
 public:
  explicit StepLog(std::string path) : path_(std::move(path)) {
    const std::filesystem::path parent = std::filesystem::path(path_).parent_path();
    std::error_code error;
    if (!parent.empty()) std::filesystem::create_directories(parent, error);
    file_.open(path_, std::ios::binary | std::ios::trunc);
    if (!file_) {
      throw std::runtime_error("--log: cannot write '" + path_ + "'" +
                               (error ? " (" + error.message() + ")" : ""));
    }
  }

  void on_start(const Scene& scene, const RunConfig&, const physics::WorldSnapshot&) override {
    tasks_ = scene.mission.tasks.size();
    std::string header;
    for (const std::string& column : step_log_columns()) {
      if (!header.empty()) header += ',';
      header += column;
    }
    for (std::size_t t = 0; t < tasks_; ++t) {
      header += ",belief_";
      header += std::to_string(t);
    }
    file_ << header << '\n';
  }

  void on_step(const StepView& view) override {
    if (view.world == nullptr) return;
    const std::size_t robots = view.world->robots.size();
    const std::vector<Traffic> traffic = traffic_of(view, robots);
    std::string rows;
    // Appends one field; every field but a row's first follows a comma. Only += (GCC 12 sees
    // overlapping copies in char + std::string under -Wrestrict).
    auto field = [&rows](std::string_view value, bool first = false) {
      if (!first) rows += ',';
      rows += value;
    };
    for (std::size_t r = 0; r < robots; ++r) {
      const physics::RobotSnapshot& body = view.world->robots[r];
      const bool alive = r < view.alive.size() ? view.alive[r] : body.alive;
      const coord::AgentState* agent = r < view.agents.size() ? &view.agents[r] : nullptr;
      const Traffic& t = traffic[r];
      field(std::to_string(view.step), true);
      field(number(view.time));
      field(std::to_string(r));
      field(alive ? "1" : "0");
      field(number(body.pose.x));
      field(number(body.pose.y));
      field(number(body.pose.theta));
      field(agent != nullptr ? coord::role_name(agent->role) : "idle");
      field(std::to_string(agent != nullptr ? agent->role_task : coord::kNone));
      field(std::to_string(agent != nullptr ? agent->executing : coord::kNone));
      field(std::to_string(agent != nullptr ? agent->leader : coord::kNone));
      field(agent != nullptr ? id_list(agent->coalition) : "");
      for (const int count : {t.sent, t.delivered, t.lost, t.received, t.missed})
        field(std::to_string(count));
      for (std::size_t task = 0; task < tasks_; ++task) {
        const bool known = agent != nullptr && task < agent->tasks.size();
        field(known ? coord::task_status_name(agent->tasks[task].status) : "free");
      }
      rows += '\n';
    }
    // Whole steps only: a run killed mid-way leaves the rows of the steps it finished.
    file_ << rows;
    file_.flush();
  }

  void on_end(const RunMetrics&) override {
    file_.flush();
    if (!file_) throw std::runtime_error("--log: cannot write '" + path_ + "'");
  }

 private:
  std::string path_;
  std::ofstream file_;
  std::size_t tasks_ = 0;
};

}  // namespace

std::vector<std::string> step_log_columns() {
  return {"step",      "time_s",    "robot",     "alive",     "x_m",    "y_m",
          "theta_rad", "role",      "role_task", "executing", "leader", "coalition",
          "sent",      "delivered", "lost",      "received",  "missed"};
}

std::unique_ptr<RunObserver> make_step_log(const std::string& path) {
  return std::make_unique<StepLog>(path);
}

}  // namespace cobuild::sim
