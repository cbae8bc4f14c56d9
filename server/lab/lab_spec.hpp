#pragma once
// A lab: many emulated devices ("seats") served by one process, each exactly as `hilbench serve`
// would serve it, with one control channel that addresses seats by name and one dashboard grid.
// A lab file (fixtures/labs/*.json, docs/lab.md) or the short form `hilbench lab --seats N` gives it:
//   { "control": "127.0.0.1:7700", "token": "teacher", "http": "127.0.0.1:8080", "pacing": "batched",
//     "defaults": { "plant": "aeroshield", "boot_ms": 2000 },
//     "seats": [ { "name": "s01", "link": "lab/s01.tty", "seed": 1, "token": "s01-secret" },
//                { "name": "f01", "plant": "furuta-seed000", "tcp": "127.0.0.1:7801" } ] }
// Everything is checked before any seat starts: unknown keys, duplicate names, links, ttys or ports,
// unknown plants, bad values, a non-loopback address without tokens — each with its own message.
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "realtime/byte_releaser.hpp"
#include "serve/serve_options.hpp"

namespace hilbench {

struct SeatSpec {
  std::string name;
  ServeOptions serve;  // plant, transport, device options, clock, record; control_token = the seat's token
  std::string where;   // "FILE: seats[3] (s04)" for messages
};

struct LabSpec {
  std::vector<SeatSpec> seats;
  std::string control;  // HOST:PORT of the lab's control channel; "" none
  std::string token;    // the teacher's: every seat; "" none
  std::string http;     // HOST:PORT of the lab's dashboard grid; "" none
  double http_rate_hz = 10;
  Pacing pacing = Pacing::batched;
  bool realtime = true;
};

// The keys a seat (and "defaults") may have.
[[nodiscard]] const std::vector<std::string>& seat_keys();

// ConfigError naming FILE, the seat and the key.
[[nodiscard]] LabSpec parse_lab(const nlohmann::json& lab, const std::string& file);
[[nodiscard]] LabSpec read_lab_file(const std::filesystem::path& file);

// `hilbench lab --seats N`: seats s01..sNN of `plant`, each on DIR/sNN.tty, or with `tcp_base`
// HOST:PORT on PORT, PORT+1, ... (PORT 0: each a free port); seeds seed, seed+1, ...
struct ShortLab {
  int seats = 0;
  std::string plant = "aeroshield";
  std::string link_dir = "lab";
  std::string tcp_base;
  std::uint64_t seed = 1;
  double boot_ms = 2000;
  std::string record_dir;  // a record per seat: DIR/sNN.csv
};
[[nodiscard]] nlohmann::json short_lab_json(const ShortLab& s);

// Checks across seats (names, links, ttys, ports) and across the lab (tokens for a non-loopback bind);
// run by parse_lab.
void check_lab(const LabSpec& lab, const std::string& file);

}  // namespace hilbench
