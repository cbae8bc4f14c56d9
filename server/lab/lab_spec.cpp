#include "lab_spec.hpp"

#include <cstdio>
#include <map>
#include <set>

#include "core/config_error.hpp"
#include "core/json_reader.hpp"
#include "core/text.hpp"
#include "device/device_spec.hpp"
#include "transport/host_port.hpp"

namespace hilbench {

namespace {

const std::vector<std::string> kTransportKeys{"link", "attach", "tcp", "rfc2217"};

std::string seat_name(int i) {
  char text[16];
  std::snprintf(text, sizeof text, "s%02d", i);
  return text;
}

// One seat's keys onto its serve options (the same meaning as serve's flags).
void apply_seat_keys(const nlohmann::json& j, SeatSpec& seat, const std::string& w) {
  ServeOptions& s = seat.serve;
  DeviceOptions& d = s.device;
  if (j.contains("plant")) s.plant = require_string(j, "plant", w);
  for (const auto& key : kTransportKeys) {
    if (!j.contains(key)) continue;
    s.link.clear();
    s.attach.clear();
    s.tcp.clear();
    s.rfc2217.clear();
    const std::string v = require_string(j, key, w);
    (key == "link" ? s.link : key == "attach" ? s.attach : key == "tcp" ? s.tcp : s.rfc2217) = v;
  }
  if (j.contains("seed")) {
    const auto& v = j.at("seed");
    if (!v.is_number_integer() || (!v.is_number_unsigned() && v.get<std::int64_t>() < 0)) {
      throw ConfigError(key_path(w, "seed") + ": expected an integer >= 0, got " + v.dump());
    }
    d.seed = v.get<std::uint64_t>();
  }
  if (j.contains("baud")) {
    const auto& v = j.at("baud");
    if (v.is_string() && v.get<std::string>() == "auto") {
      d.baud_auto = true;
      d.baud.reset();
    } else {
      d.baud = static_cast<long>(require_number_in(v, 300, 4'000'000, key_path(w, "baud") + " (or \"auto\")"));
      d.baud_auto = false;
    }
  }
  if (j.contains("micros_start")) {
    d.micros_start_us = static_cast<std::uint32_t>(require_number_in(j.at("micros_start"), 0, 4294967295.0, key_path(w, "micros_start")));
  }
  if (j.contains("boot_ms")) d.boot_ms = require_number_in(j.at("boot_ms"), 0, 60'000, key_path(w, "boot_ms"));
  if (j.contains("reset_on_open")) d.reset_on_open = require_boolean(j.at("reset_on_open"), key_path(w, "reset_on_open"));
  if (j.contains("faults")) d.faults = require_strings(j.at("faults"), key_path(w, "faults"));
  if (j.contains("i2c_us")) d.i2c_read_us = require_number_in(j.at("i2c_us"), 0, 1e6, key_path(w, "i2c_us"));
  if (j.contains("i2c_jitter")) d.i2c_jitter = require_string(j, "i2c_jitter", w);
  if (j.contains("loop_jitter")) d.loop_jitter = require_string(j, "loop_jitter", w);
  if (j.contains("pwm")) d.pwm = require_string(j, "pwm", w);
  if (j.contains("clock")) {
    const std::string c = require_string(j, "clock", w);
    if (c != "real" && c != "lockstep") throw ConfigError(key_path(w, "clock") + ": expected real or lockstep, got '" + c + "'");
    s.clock = c == "real" ? ClockMode::real : ClockMode::lockstep;
  }
  if (j.contains("ts")) s.ts_s = require_number_in(j.at("ts"), 1e-4, 10, key_path(w, "ts"));
  if (j.contains("record")) s.record = require_string(j, "record", w);
  if (j.contains("token")) s.control_token = require_string(j, "token", w);
  if (j.contains("http")) s.http = require_string(j, "http", w);
}

}  // namespace

const std::vector<std::string>& seat_keys() {
  static const std::vector<std::string> keys{"name",  "plant",      "link",        "attach", "tcp",   "rfc2217", "seed",   "baud",  "boot_ms", "micros_start",
                                             "reset_on_open", "faults", "i2c_us", "i2c_jitter", "loop_jitter", "pwm", "clock", "ts", "record",
                                             "token", "http"};
  return keys;
}

LabSpec parse_lab(const nlohmann::json& lab, const std::string& file) {
  const std::string top = file + ":";
  require_object(lab, top);
  reject_unknown_keys(lab, {"description", "control", "token", "http", "http_rate", "pacing", "realtime", "defaults", "seats"}, top);
  LabSpec spec;
  if (lab.contains("control")) spec.control = require_string(lab, "control", top);
  if (lab.contains("token")) spec.token = require_string(lab, "token", top);
  if (lab.contains("http")) spec.http = require_string(lab, "http", top);
  if (lab.contains("http_rate")) spec.http_rate_hz = require_number_in(lab.at("http_rate"), 1, 60, key_path(top, "http_rate"));
  if (lab.contains("pacing")) spec.pacing = parse_pacing(require_string(lab, "pacing", top), key_path(top, "pacing"));
  if (lab.contains("realtime")) spec.realtime = require_boolean(lab.at("realtime"), key_path(top, "realtime"));

  SeatSpec defaults;
  if (lab.contains("defaults")) {
    const std::string w = key_path(top, "defaults");
    const nlohmann::json& d = require_object_key(lab, "defaults", top);
    std::vector<std::string> allowed = seat_keys();
    std::erase_if(allowed, [](const std::string& k) {
      // What must differ from seat to seat cannot be a default.
      return k == "name" || k == "link" || k == "attach" || k == "tcp" || k == "rfc2217" || k == "record" || k == "token" || k == "http";
    });
    reject_unknown_keys(d, allowed, w);
    apply_seat_keys(d, defaults, w);
  }
  const nlohmann::json& seats = require_key(lab, "seats", top);
  if (!seats.is_array() || seats.empty()) throw ConfigError(key_path(top, "seats") + ": expected a non-empty array of seats");
  for (std::size_t i = 0; i < seats.size(); ++i) {
    std::string w = key_path(top, "seats") + "[" + std::to_string(i) + "]";
    const nlohmann::json& j = seats.at(i);
    require_object(j, w);
    SeatSpec seat = defaults;
    seat.name = require_string(j, "name", w);
    if (seat.name.empty() || seat.name.find_first_of(" \t/\"\\") != std::string::npos) {
      throw ConfigError(key_path(w, "name") + ": '" + seat.name + "': a seat's name is one word without '/', quotes or spaces");
    }
    w += " (" + seat.name + ")";
    reject_unknown_keys(j, seat_keys(), w);
    int transports = 0;
    for (const auto& key : kTransportKeys) transports += j.contains(key) ? 1 : 0;
    if (transports > 1) throw ConfigError(w + ": link, attach, tcp and rfc2217 are alternatives; give one");
    apply_seat_keys(j, seat, w);
    if (transports == 0) seat.serve.link = "lab/" + seat.name + ".tty";
    seat.where = w;
    spec.seats.push_back(std::move(seat));
  }
  for (SeatSpec& seat : spec.seats) {
    seat.serve.pacing = spec.pacing;
    seat.serve.realtime = spec.realtime;
    seat.serve.teacher_token = spec.token;
    try {
      (void)load_device_spec(seat.serve.plant);  // unknown plant or bad files: named now, before any seat starts
    } catch (const ConfigError& e) {
      throw ConfigError(seat.where + ": plant: " + e.what());
    }
  }
  check_lab(spec, file);
  return spec;
}

void check_lab(const LabSpec& lab, const std::string& file) {
  std::map<std::string, std::string> names, links, ttys, ports;
  const auto once = [&](std::map<std::string, std::string>& seen, const std::string& key, const std::string& what, const SeatSpec& seat) {
    const auto [it, inserted] = seen.emplace(key, seat.name);
    if (!inserted) throw ConfigError(seat.where + ": " + what + " is also seat " + it->second + "'s");
  };
  bool every_seat_has_a_token = true;
  for (const SeatSpec& seat : lab.seats) {
    once(names, seat.name, "name '" + seat.name + "'", seat);
    const ServeOptions& s = seat.serve;
    if (!s.link.empty()) once(links, std::filesystem::absolute(s.link).lexically_normal().string(), "link " + s.link, seat);
    if (!s.attach.empty()) once(ttys, std::filesystem::absolute(s.attach).lexically_normal().string(), "tty " + s.attach, seat);
    for (const std::string* address : {&s.tcp, &s.rfc2217, &s.http}) {
      if (address->empty()) continue;
      const HostPort hp = parse_host_port(*address, seat.where);
      if (hp.port != 0) once(ports, std::to_string(hp.port), "port " + std::to_string(hp.port), seat);
      if (!is_loopback(hp.host) && s.control_token.empty() && lab.token.empty()) {
        throw ConfigError(seat.where + ": " + *address + ": a non-loopback address needs a token (the seat's \"token\" or the lab's)");
      }
    }
    if (!s.record.empty()) once(links, std::filesystem::absolute(s.record).lexically_normal().string(), "record file " + s.record, seat);
    every_seat_has_a_token = every_seat_has_a_token && !s.control_token.empty();
  }
  for (const auto& [key, address] : {std::pair<const char*, const std::string*>{"control", &lab.control}, {"http", &lab.http}}) {
    if (address->empty()) continue;
    const HostPort hp = parse_host_port(*address, file + ": " + key);
    if (hp.port != 0 && ports.contains(std::to_string(hp.port))) {
      throw ConfigError(file + ": " + key + ": port " + std::to_string(hp.port) + " is also seat " + ports.at(std::to_string(hp.port)) + "'s");
    }
    if (hp.port != 0) ports.emplace(std::to_string(hp.port), std::string("the lab's ") + key);
    if (!is_loopback(hp.host) && lab.token.empty() && !every_seat_has_a_token) {
      throw ConfigError(file + ": " + key + ": " + *address +
                        ": binding to a non-loopback address needs tokens: the lab's \"token\" (the teacher's) or one per seat");
    }
  }
}

LabSpec read_lab_file(const std::filesystem::path& file) { return parse_lab(read_json_file(file), file.string()); }

nlohmann::json short_lab_json(const ShortLab& s) {
  if (s.seats < 1 || s.seats > 1000) throw ConfigError("--seats: expected 1..1000 seats, got " + std::to_string(s.seats));
  nlohmann::json seats = nlohmann::json::array();
  HostPort base;
  if (!s.tcp_base.empty()) base = parse_host_port(s.tcp_base, "--tcp");
  for (int i = 1; i <= s.seats; ++i) {
    const std::string name = seat_name(i);
    nlohmann::json seat = {{"name", name}, {"seed", s.seed + static_cast<std::uint64_t>(i - 1)}};
    if (!s.tcp_base.empty()) {
      const int port = base.port == 0 ? 0 : base.port + i - 1;
      if (port > 65535) throw ConfigError("--tcp " + s.tcp_base + ": " + std::to_string(s.seats) + " seats from that port pass 65535");
      seat["tcp"] = base.host + ":" + std::to_string(port);
    } else {
      seat["link"] = (std::filesystem::path(s.link_dir) / (name + ".tty")).string();
    }
    if (!s.record_dir.empty()) seat["record"] = (std::filesystem::path(s.record_dir) / (name + ".csv")).string();
    seats.push_back(seat);
  }
  return {{"defaults", {{"plant", s.plant}, {"boot_ms", s.boot_ms}}}, {"seats", seats}};
}

}  // namespace hilbench
