// Fuzzes the dashboard's WebSocket side: a valid upgrade of /ws, and once the server's 101 has arrived,
// the input's bytes as the client's frames (masked, as a browser sends them: the fuzzer learns the
// header; the seeds use the zero mask so their payloads read as plain JSON), served by the real
// WebSocketSession of a lockstep ServeSession's dashboard over an in-memory stream (dashboard_rig.hpp).
//
// Input: [mode] then the frames. mode bit 0: the dashboard needs the control token "fuzz-token", so a page
// must say {"cmd":"hello","token":"fuzz-token"} before its actions count.
// Findings besides crashes: a connection never closed after the client's end (a hang), an exception
// escaping a handler (it would escape the serve process's io_context.run()).
#include <cstdint>
#include <string_view>

#include "dashboard_rig.hpp"
#include "fuzz_support.hpp"

namespace {
constexpr std::string_view kUpgrade =
    "GET /ws HTTP/1.1\r\n"
    "Host: 127.0.0.1\r\n"
    "Upgrade: websocket\r\n"
    "Connection: Upgrade\r\n"
    "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n"
    "Sec-WebSocket-Version: 13\r\n"
    "\r\n";
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  hilbench::fuzz::silence_streams();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const bool token = (data[0] & 1) != 0;
  hilbench::fuzz::refused_cleanly_or_ran("websocket", [&] {
    hilbench::fuzz::DashboardRig rig(token ? "fuzz-token" : "");
    const auto upgrade = std::span(reinterpret_cast<const std::uint8_t*>(kUpgrade.data()), kUpgrade.size());
    const std::string reply = rig.serve(upgrade, hilbench::fuzz::bytes(data + 1, size - 1));
    if (!reply.starts_with("HTTP/1.1 101")) hilbench::fuzz::finding("websocket", "the upgrade was not accepted: " + reply.substr(0, 200));
  });
  return 0;
}
