#include "scenario_file.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/config_error.hpp"
#include "core/json_reader.hpp"
#include "core/text.hpp"
#include "plant/integrator_settings.hpp"

namespace hilbench::scenario {

namespace {

void check_time(double t, double duration, const std::string& where) {
  if (t < 0.0 || t > duration) {
    fail_at(where, format_number(t) + " s is outside the run [0, " + format_number(duration) + "] s");
  }
}

const std::vector<std::string> kEventKinds{"tap", "fault", "clear", "set", "torque", "hold", "release", "reset"};

Event parse_event(const nlohmann::json& e, double duration, const std::string& where) {
  if (!e.is_object()) fail_at(where, "expected an object {\"at_s\": T, \"KIND\": {...}}, got " + json_type_name(e));
  if (!e.contains("at_s")) fail_at(where + ".at_s", "missing key");
  Event out;
  out.where = where;
  out.at_s = require_finite(e.at("at_s"), where + ".at_s");
  check_time(out.at_s, duration, where + ".at_s");
  for (const auto& [key, value] : e.items()) {
    if (key == "at_s") continue;
    if (std::find(kEventKinds.begin(), kEventKinds.end(), key) == kEventKinds.end()) {
      fail_at(where + "." + key, "unknown event (known: tap, fault, clear, set, torque, hold, release, reset)");
    }
    if (!out.kind.empty()) fail_at(where + "." + key, "one event per entry (this one already has '" + out.kind + "')");
    out.kind = key;
    if (key == "clear" && value.is_string()) {
      out.request = {{"name", value}};
    } else if ((key == "release" || key == "reset") && value.is_null()) {
      out.request = nlohmann::json::object();
    } else if (!value.is_object()) {
      fail_at(where + "." + key, "expected an object of the control request's fields, got " + json_type_name(value));
    } else {
      out.request = value;
    }
    if (out.request.contains("cmd")) fail_at(where + "." + key + ".cmd", "the event's kind is its key; no 'cmd' here");
    out.request["cmd"] = key;
  }
  if (out.kind.empty()) fail_at(where, "no event (one of tap, fault, clear, set, torque, hold, release, reset)");
  return out;
}

Assertion parse_assertion(const nlohmann::json& a, double duration, const std::string& where) {
  if (!a.is_object()) fail_at(where, "expected an object, got " + json_type_name(a));
  reject_unknown_keys(a, {"signal", "metric", "from_s", "to_s", "below", "above", "near", "tol", "ref", "ref_signal", "band",
                "rise_low_pct", "rise_high_pct"}, where);
  Assertion out;
  out.where = where;
  out.source = a;
  out.signal = require_string(a, "signal", where);
  out.metric = require_string(a, "metric", where);
  const auto& metrics = known_metrics();
  if (std::find(metrics.begin(), metrics.end(), out.metric) == metrics.end()) {
    const std::string list = join(metrics);
    fail_at(where + ".metric", "unknown metric '" + out.metric + "' (known: " + list + ")");
  }
  out.to_s = duration;
  if (a.contains("from_s")) out.from_s = require_finite(a.at("from_s"), where + ".from_s");
  if (a.contains("to_s")) out.to_s = require_finite(a.at("to_s"), where + ".to_s");
  check_time(out.from_s, duration, where + ".from_s");
  check_time(out.to_s, duration, where + ".to_s");
  if (!(out.from_s < out.to_s)) fail_at(where, "empty window: from_s " + format_number(out.from_s) + " >= to_s " + format_number(out.to_s));
  const auto opt = [&](const char* key) -> std::optional<double> {
    if (!a.contains(key)) return std::nullopt;
    return require_finite(a.at(key), where + "." + key);
  };
  out.below = opt("below");
  out.above = opt("above");
  out.near = opt("near");
  out.tol = opt("tol");
  out.band = opt("band");
  if (auto v = opt("rise_low_pct")) out.rise_low_pct = *v;
  if (auto v = opt("rise_high_pct")) out.rise_high_pct = *v;
  if (!(out.rise_low_pct >= 0 && out.rise_low_pct < out.rise_high_pct && out.rise_high_pct <= 100)) {
    fail_at(where, "rise limits must satisfy 0 <= rise_low_pct < rise_high_pct <= 100");
  }
  if (out.near.has_value() != out.tol.has_value()) fail_at(where + (out.near ? ".tol" : ".near"), "near and tol go together");
  if (out.tol && *out.tol < 0) fail_at(where + ".tol", "expected >= 0");
  if (!out.below && !out.above && !out.near) fail_at(where, "no expectation: give below, above, or near with tol");
  if (out.near && (out.below || out.above)) fail_at(where + ".near", "give either near/tol or below/above, not both");
  if (out.below && out.above && !(*out.above < *out.below) && out.metric != "never") {
    fail_at(where, "above " + format_number(*out.above) + " and below " + format_number(*out.below) + " leave nothing that passes");
  }
  if (a.contains("ref")) out.ref = parse_schedule(a.at("ref"), where + ".ref");
  if (a.contains("ref_signal")) out.ref_signal = require_string(a, "ref_signal", where);
  if (out.ref && !out.ref_signal.empty()) fail_at(where + ".ref_signal", "give ref or ref_signal, not both");
  if (out.metric == "rms_error" && !out.ref && out.ref_signal.empty()) fail_at(where, "rms_error needs ref (a number or [[t, v], ...]) or ref_signal");
  if (out.metric == "settling_time" && !out.band) fail_at(where + ".band", "missing key (settling band, in the signal's unit)");
  if (out.band && *out.band <= 0) fail_at(where + ".band", "expected > 0");
  const bool ref_metric = out.metric == "rms_error" || out.metric == "settling_time" || out.metric == "rise_time" || out.metric == "overshoot_pct";
  if ((out.ref || !out.ref_signal.empty()) && !ref_metric) fail_at(where + ".ref", "metric '" + out.metric + "' takes no reference");
  if (out.band && out.metric != "settling_time") fail_at(where + ".band", "only settling_time takes a band");
  return out;
}

}  // namespace

double Schedule::at(double t) const {
  double v = steps.front().second;
  for (const auto& [t0, value] : steps) {
    if (t + 1e-12 >= t0) v = value;
  }
  return v;
}

Schedule parse_schedule(const nlohmann::json& value, const std::string& where) {
  Schedule s;
  if (value.is_number()) {
    s.steps.emplace_back(0.0, require_finite(value, where));
    return s;
  }
  if (!value.is_array() || value.empty()) fail_at(where, "expected a number or [[t, value], ...], got " + json_type_name(value));
  for (std::size_t i = 0; i < value.size(); ++i) {
    const std::string w = where + "[" + std::to_string(i) + "]";
    const auto& step = value[i];
    if (!step.is_array() || step.size() != 2) fail_at(w, "expected [t, value]");
    const double t = require_finite(step[0], w + "[0]");
    const double v = require_finite(step[1], w + "[1]");
    if (i == 0 && t != 0.0) fail_at(w + "[0]", "the first step starts at 0");
    if (i > 0 && !(t > s.steps.back().first)) fail_at(w + "[0]", "times must increase");
    s.steps.emplace_back(t, v);
  }
  return s;
}

const std::vector<std::string>& known_metrics() {
  static const std::vector<std::string> m{"final", "min", "max", "max_abs", "mean", "rms_error", "settling_time",
                                          "rise_time", "overshoot_pct", "count", "never", "always"};
  return m;
}

Scenario load_scenario(const std::filesystem::path& file) {
  const nlohmann::json j = read_json_file(file);
  const std::string where = file.string();
  const std::string root = where + ":";  // the top level, for key_path()
  Scenario s;
  s.file = file;
  if (!j.is_object()) fail_at(where, "expected a JSON object");
  reject_unknown_keys(j, {"name", "description", "plant", "overrides", "initial", "boot_state", "clock", "duration_s", "boot_ms", "seed",
                "controller", "events", "assert", "plot", "tags"}, root);
  s.name = require_string(j, "name", root);
  if (s.name.empty() || s.name.find_first_of("/ \t\n") != std::string::npos) fail_at(where + ": name", "expected a non-empty name without '/' or spaces");
  if (j.contains("description")) s.description = require_string(j, "description", root);
  s.plant = require_string(j, "plant", root);
  if (s.plant.find('/') != std::string::npos || s.plant.ends_with(".json")) {
    const std::filesystem::path p(s.plant);
    if (p.is_relative()) s.plant = (file.parent_path() / p).lexically_normal().string();
  }
  if (j.contains("overrides")) {
    s.overrides = require_object_key(j, "overrides", root);
    reject_unknown_keys(s.overrides, {"params", "integrator"}, key_path(root, "overrides"));
    if (s.overrides.contains("integrator")) {
      // e.g. {"method": "rk4", "rk4_step_s": 0.001}: validated against the plant file's settings.
      if (!s.overrides.at("integrator").is_object()) fail_at(where + ": overrides.integrator", "expected an object");
      nlohmann::json merged = to_json(IntegratorSettings{});
      merged.merge_patch(s.overrides.at("integrator"));
      (void)parse_integrator_settings(merged, where + ": overrides.integrator");
    }
    if (s.overrides.contains("params") && !s.overrides.at("params").is_object()) fail_at(where + ": overrides.params", "expected an object");
  }
  if (j.contains("duration_s")) s.duration_s = require_finite(j.at("duration_s"), where + ": duration_s");
  else fail_at(where + ": duration_s", "missing key");
  if (!(s.duration_s > 0 && s.duration_s <= 86400)) fail_at(where + ": duration_s", "expected 0 < duration_s <= 86400");
  if (j.contains("clock")) {
    const std::string c = require_string(j, "clock", root);
    if (c == "lockstep") s.clock = ClockMode::lockstep;
    else if (c == "real") s.clock = ClockMode::real;
    else fail_at(where + ": clock", "expected 'lockstep' or 'real', got '" + c + "'");
  }
  if (j.contains("boot_ms")) {
    s.boot_ms = require_finite(j.at("boot_ms"), where + ": boot_ms");
    if (!(s.boot_ms >= 1 && s.boot_ms <= 60000)) fail_at(where + ": boot_ms", "expected 1..60000");
  }
  if (j.contains("seed")) {
    if (!j.at("seed").is_number_unsigned()) fail_at(where + ": seed", "expected a non-negative integer");
    s.seed = j.at("seed").get<std::uint64_t>();
  }
  if (j.contains("initial")) {
    const auto& init = require_object_key(j, "initial", root);
    for (const auto& [key, value] : init.items()) s.initial[key] = require_finite(value, where + ": initial." + key);
  }
  if (j.contains("boot_state")) {
    const auto& init = require_object_key(j, "boot_state", root);
    for (const auto& [key, value] : init.items()) s.boot_state[key] = require_finite(value, where + ": boot_state." + key);
  }
  s.controller = require_object_key(j, "controller", root);
  s.controller_type = require_string(s.controller, "type", key_path(root, "controller"));
  if (!s.controller.contains("period_s")) fail_at(where + ": controller.period_s", "missing key (the host's sample period, s)");
  s.period_s = require_finite(s.controller.at("period_s"), where + ": controller.period_s");
  if (!(s.period_s >= 1e-4 && s.period_s <= s.duration_s)) {
    fail_at(where + ": controller.period_s", "expected 0.0001 <= period_s <= duration_s");
  }
  if (j.contains("events")) {
    const auto& ev = j.at("events");
    if (!ev.is_array()) fail_at(where + ": events", "expected an array");
    for (std::size_t i = 0; i < ev.size(); ++i) s.events.push_back(parse_event(ev[i], s.duration_s, where + ": events[" + std::to_string(i) + "]"));
    std::stable_sort(s.events.begin(), s.events.end(), [](const Event& a, const Event& b) { return a.at_s < b.at_s; });
  }
  if (!j.contains("assert")) fail_at(where + ": assert", "missing key (a scenario without assertions judges nothing)");
  const auto& as = j.at("assert");
  if (!as.is_array() || as.empty()) fail_at(where + ": assert", "expected a non-empty array");
  for (std::size_t i = 0; i < as.size(); ++i) s.assertions.push_back(parse_assertion(as[i], s.duration_s, where + ": assert[" + std::to_string(i) + "]"));
  if (j.contains("plot")) {
    const auto& p = j.at("plot");
    if (!p.is_array()) fail_at(where + ": plot", "expected an array of signal names");
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (!p[i].is_string()) fail_at(where + ": plot[" + std::to_string(i) + "]", "expected a signal name");
      s.plot.push_back(p[i].get<std::string>());
    }
  }
  if (j.contains("tags")) {
    // Labels for `hilbench suite --tag / --exclude-tag` (e.g. "aeroshield", "slow", "real-clock").
    const auto& t = j.at("tags");
    if (!t.is_array()) fail_at(where + ": tags", "expected an array of tag names");
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (!t[i].is_string() || t[i].get<std::string>().empty() ||
          t[i].get<std::string>().find_first_of(" ,\t\n") != std::string::npos) {
        fail_at(where + ": tags[" + std::to_string(i) + "]", "expected a tag name without spaces or commas");
      }
      s.tags.push_back(t[i].get<std::string>());
    }
  }
  return s;
}

}  // namespace hilbench::scenario
