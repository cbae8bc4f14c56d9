// Fuzzes the control channel's requests: newline-delimited JSON, each line through the envelope every
// front end shares (ControlDispatcher: JSON syntax, object, token) into a real lockstep ServeSession's
// command table, exactly as ControlServer hands a line over; every response is serialized as the
// channel writes it. Between two requests the host sends one command (a device without commands is run
// one host period instead), so edits of the plant, faults and resets act on a running device.
//
// Input: request lines. An optional first line "#plant NAME" picks the plant (a preset; default
// aeroshield) and "#token TOKEN" makes the channel need that token. At most 256 requests are taken.
//
// Findings besides crashes: a response that is not an object with a boolean "ok", one the channel writes
// as something that does not parse back, and an "internal error" (an exception other than the
// ConfigError that names what was wrong escaped a command).
#include <boost/asio/io_context.hpp>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "control/control_dispatch.hpp"
#include "core/json_wire.hpp"
#include "fuzz_support.hpp"
#include "serve/serve_session.hpp"
#include "transport/memory_transport.hpp"

namespace hilbench {
namespace {

constexpr std::size_t kMaxRequests = 256;

std::vector<std::string_view> lines_of(std::string_view in) {
  std::vector<std::string_view> lines;
  while (!in.empty() && lines.size() < kMaxRequests) {
    const auto end = in.find('\n');
    lines.push_back(in.substr(0, end));
    if (end == std::string_view::npos) break;
    in.remove_prefix(end + 1);
  }
  return lines;
}

void check_response(const nlohmann::json& response) {
  const std::string written = wire_json(response);  // what ControlServer writes
  if (!nlohmann::json::accept(written)) fuzz::finding("control", "the channel wrote a line that is not JSON: " + written);
  if (!response.is_object() || !response.contains("ok") || !response.at("ok").is_boolean()) {
    fuzz::finding("control", "a response without a boolean \"ok\": " + written);
  }
  if (response.at("ok") == false) {
    const auto error = response.find("error");
    if (error == response.end() || !error->is_string()) fuzz::finding("control", "a refusal without an error message: " + written);
    if (error->get<std::string>().starts_with("internal error")) fuzz::finding("control", written);
  }
}

void run(std::string_view input) {
  std::vector<std::string_view> lines = lines_of(input);
  ServeOptions options;
  options.clock = ClockMode::lockstep;
  options.realtime = false;
  options.device.boot_ms = 0;
  std::size_t first = 0;
  for (; first < lines.size() && lines[first].starts_with('#'); ++first) {
    const std::string_view line = lines[first];
    if (line.starts_with("#plant ")) options.plant = std::string(line.substr(7));
    if (line.starts_with("#token ")) options.control_token = std::string(line.substr(7));
  }
  // Only presets: a path would let the input read any file.
  if (options.plant.find('/') != std::string::npos || options.plant.ends_with(".json")) return;

  boost::asio::io_context io;
  auto transport = std::make_unique<MemoryTransport>();
  MemoryTransport& host = *transport;
  std::unique_ptr<ServeSession> session;
  if (!fuzz::refused_cleanly_or_ran("control", [&] { session = std::make_unique<ServeSession>(io, options, std::move(transport)); })) {
    return;  // an unknown plant name
  }
  (void)session->start();
  host.host_open(0);
  (void)host.host_take();
  ControlDispatcher dispatcher(options.control_token, [&](const nlohmann::json& request) { return session->control(request); });
  const std::vector<std::uint8_t> command(session->protocol().command.size(), 0);
  for (std::size_t i = first; i < lines.size(); ++i) {
    check_response(dispatcher.respond(std::string(lines[i])));
    if (!command.empty()) {
      host.host_write(command, 0);
    } else {
      session->listen_until(session->engine().lockstep_time() + from_seconds(options.ts_s));
    }
    (void)host.host_take();
  }
  nlohmann::json look = {{"cmd", "state"}};
  if (!options.control_token.empty()) look["token"] = options.control_token;
  check_response(dispatcher.respond(std::move(look)));
  session->stop();
}

}  // namespace
}  // namespace hilbench

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  hilbench::fuzz::silence_streams();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string input = hilbench::fuzz::text(data, size);
  hilbench::fuzz::refused_cleanly_or_ran("control", [&] { hilbench::run(input); });
  return 0;
}
