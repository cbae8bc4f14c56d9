// Uses the installed client library and controllers: a command encoded and a reply decoded as
// hilbench's wire format says, and one PID update.
#include <array>
#include <cstdio>
#include <cstring>

#include "aeroshield_packet.hpp"
#include "control_math/pid.hpp"

int main() {
  const auto command = hilbench::client::encode_command(12.5f);
  std::array<std::uint8_t, hilbench::client::kPacketSize> reply{};
  std::memcpy(reply.data() + 8, command.data(), command.size());  // the echo field
  const auto packet = hilbench::client::AeroShieldPacket::decode(reply);
  hilbench::controllers::PidConfig config;
  config.kp = 1.0;
  hilbench::controllers::Pid pid(config);
  const double u = pid.update(10.0, 4.0, 0.02);
  std::printf("echo %g, pid %g\n", packet.control, u);
  return packet.control == 12.5f && u > 0 ? 0 : 1;
}
