// The scene's [radio] table: the loss model and the medium's impairments (docs/radio.md).
#include "cobuild/sim/radio.hpp"
#include "cobuild/sim/scene.hpp"
#include "scene_internal.hpp"

namespace cobuild::sim::scene_detail {
namespace {

// cobuild's limits: a delay beyond this many steps is no radio; bursts beyond it no channel.
constexpr int kMaxDelay = 1000;
constexpr double kMaxBurstLength = 100000.0;  // steps
constexpr double kMaxRange = 1e6;             // m

RadioModel read_model(const Table& radio, RadioModel fallback) {
  if (!radio.has("model")) return fallback;
  const std::string name = radio.required_string("model");
  for (const RadioModel model :
       {RadioModel::independent, RadioModel::gilbert_elliott, RadioModel::distance}) {
    if (name == radio_model_name(model)) return model;
  }
  radio.fail("model", "unknown radio model '" + name +
                          "'; expected \"independent\", \"gilbert_elliott\" or \"distance\"");
}

BurstScope read_scope(const Table& radio, BurstScope fallback) {
  if (!radio.has("burst_scope")) return fallback;
  const std::string name = radio.required_string("burst_scope");
  if (name == burst_scope_name(BurstScope::link)) return BurstScope::link;
  if (name == burst_scope_name(BurstScope::receiver)) return BurstScope::receiver;
  radio.fail("burst_scope",
             "unknown burst scope '" + name + "'; expected \"link\" or \"receiver\"");
}

}  // namespace

void read_radio(const Table& top, RadioParams& params) {
  const auto radio = top.table("radio", {"model", "loss", "burst_length", "burst_scope", "range",
                                         "range_limited", "max_delay", "duplicate", "reorder"});
  if (!radio) return;
  params.model = read_model(*radio, params.model);
  params.loss = radio->number("loss", params.loss, Bounds::closed(0.0, 1.0));
  params.burst_length =
      radio->number("burst_length", params.burst_length, Bounds::closed(1.0, kMaxBurstLength));
  params.burst_scope = read_scope(*radio, params.burst_scope);
  params.range = radio->number("range", params.range, Bounds::open_closed(0.0, kMaxRange));
  params.range_limited = radio->boolean("range_limited", params.range_limited);
  params.max_delay = radio->integer("max_delay", params.max_delay, Bounds::closed(1, kMaxDelay));
  params.duplicate = radio->number("duplicate", params.duplicate, Bounds::closed(0.0, 1.0));
  params.reorder = radio->number("reorder", params.reorder, Bounds::closed(0.0, 1.0));
}

}  // namespace cobuild::sim::scene_detail
