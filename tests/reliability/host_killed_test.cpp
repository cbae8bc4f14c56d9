// A host process killed (SIGKILL) mid-packet, 500 times in a row, then a clean session on the same
// server: the banner, the boot packet and 1000 commands echoed bit for bit (the patterns of
// ServeTest.EchoesOneThousandRandomBitPatternsExactly), nothing extra; what the killed hosts wrote was
// answered (whole commands) or discarded (partial ones, by the resets their successors' opens caused),
// none of it reached a later session; the server holds the same descriptors and threads as before.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <random>

#include "core/termios_speed.hpp"
#include "reliability/busy_host.hpp"
#include "reliability/process_usage.hpp"
#include "support/control_client.hpp"
#include "support/serial_host.hpp"
#include "support/serve_process.hpp"
#include "support/temp_dir.hpp"

namespace hilbench::test {
namespace {

constexpr std::size_t kBanner = 22;  // "--- MCU starting ---\r\n"
constexpr std::size_t kPacket = 24;

// Where the host is when it dies.
enum class KillPoint {
  booting,      // it opened the port and wrote part of a command at once, during the MCU's boot
  mid_command,  // after the banner and the boot packet, part of a command
  mid_reply,    // a whole command and part of the next, killed once the reply has begun to arrive
};

// n bytes, waiting at most timeout_ms for each read (a wake-up without data, as the server's flush at
// an open gives, is waited again).
std::size_t read_exact(int fd, std::uint8_t* out, std::size_t n, int timeout_ms) {
  std::size_t got = 0;
  while (got < n) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, timeout_ms) <= 0) break;
    const ssize_t r = ::read(fd, out + got, n - got);
    if (r < 0 && (errno == EAGAIN || errno == EINTR)) continue;
    if (r <= 0) break;
    got += static_cast<std::size_t>(r);
  }
  return got;
}

// The host process: goes as far as `at`, tells the parent on `told` and waits to be killed. Its exit
// codes (only if something fails before) say where it stopped.
[[noreturn]] void killed_host(const std::string& link, KillPoint at, std::size_t partial, int told) {
  const int fd = ::open(link.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
  if (fd < 0 || !configure_raw(fd, 250000)) ::_exit(2);
  std::uint8_t in[kBanner + kPacket];
  if (at != KillPoint::booting && read_exact(fd, in, sizeof in, 5000) != sizeof in) ::_exit(3);
  // u = 0: the motor stays off, so the plant is at rest when the clean session boots.
  const std::uint8_t zeros[8] = {};
  const std::size_t n = at == KillPoint::mid_reply ? 4 + partial : partial;
  if (::write(fd, zeros, n) != static_cast<ssize_t>(n)) ::_exit(4);
  if (at == KillPoint::mid_reply && read_exact(fd, in, 1, 5000) != 1) ::_exit(5);
  const char done = 'k';
  if (::write(told, &done, 1) != 1) ::_exit(6);
  for (;;) ::pause();
}

TEST(HostKilled, FiveHundredTimesMidPacketThenACleanSessionIsBitExact) {
  TempDir dir;
  ServeProcess server({"--link", (dir / "dev.tty").string(), "--boot-ms", "1", "--no-realtime", "--control", "127.0.0.1:0"});
  ControlClient control(control_port(server.ready_line()));
  {
    // One clean session first, so that the descriptors and threads compared are those of a server
    // that has served a host.
    SerialHost warm(server.link(), 250000);
    open_and_boot(warm);
  }
  const ProcessUsage before = process_usage(server.pid());
  std::mt19937 rng(500);
  std::uniform_int_distribution<int> kind(0, 2), part(1, 3);
  int mid_reply = 0;
  std::size_t written = 0;
  for (int i = 0; i < 500; ++i) {
    const auto at = static_cast<KillPoint>(kind(rng));
    const std::size_t partial = static_cast<std::size_t>(part(rng));
    int pipe_fds[2];
    ASSERT_EQ(::pipe(pipe_fds), 0);
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      ::close(pipe_fds[0]);
      killed_host(server.link(), at, partial, pipe_fds[1]);
    }
    ::close(pipe_fds[1]);
    char done = 0;
    pollfd p{pipe_fds[0], POLLIN, 0};
    const bool told = ::poll(&p, 1, 10'000) == 1 && ::read(pipe_fds[0], &done, 1) == 1;
    ::close(pipe_fds[0]);
    ::kill(child, SIGKILL);
    int status = 0;
    ::waitpid(child, &status, 0);
    ASSERT_TRUE(told) << "host " << i << " (kill point " << static_cast<int>(at) << ") stopped early, exit "
                      << (WIFEXITED(status) ? WEXITSTATUS(status) : -1) << " (3: no banner and boot packet after its open, 5: no reply)";
    ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
    // The next host opens once the server has seen this one go (its unread bytes are dropped then): a
    // host opening within that moment could read them (docs/reliability.md, "a host killed").
    ASSERT_TRUE(eventually([&] { return !control.request(R"({"cmd":"state"})").at("host_connected").get<bool>(); }, 30.0)) << "host " << i;
    written += (at == KillPoint::mid_reply ? 4 : 0) + partial;
    if (at == KillPoint::mid_reply) ++mid_reply;
  }

  // The clean session: exactly what ServeTest expects of a fresh server.
  SerialHost host(server.link(), 250000);
  const std::string banner = host.read_line();
  ASSERT_EQ(banner, "--- MCU starting ---\r\n");
  const auto boot_bytes = host.read(kPacket);
  ASSERT_EQ(boot_bytes.size(), kPacket);
  const AeroPacket boot = AeroPacket::decode(boot_bytes);
  EXPECT_EQ(boot.control, 0.0f);
  EXPECT_EQ(boot.dt, 0u);
  EXPECT_EQ(boot.output, 0.0f) << "calibrated zero at rest";
  EXPECT_FLOAT_EQ(boot.potentiometer, 50.0f);
  EXPECT_TRUE(host.read(1, 0.2).empty()) << "nothing unsolicited after the boot packet";
  std::mt19937 patterns_rng(1234);
  std::vector<std::uint32_t> patterns{0x7fc00000u, 0x7fc12345u, 0x7f800001u, 0xffffffffu, 0x7f800000u, 0xff800000u, 0x80000000u};
  while (patterns.size() < 1000) patterns.push_back(patterns_rng());
  for (const std::uint32_t bits : patterns) {
    std::vector<std::uint8_t> b(4);
    std::memcpy(b.data(), &bits, 4);
    host.write(b);
    const auto reply = host.read(kPacket);
    ASSERT_EQ(reply.size(), kPacket);
    ASSERT_EQ(AeroPacket::decode(reply).control_bits, bits) << std::hex << bits;
  }
  EXPECT_TRUE(host.read(1, 0.2).empty()) << "one reply per command, nothing more";
  const ProcessUsage after = process_usage(server.pid());
  EXPECT_EQ(after.fds, before.fds) << "descriptors held by the server";
  EXPECT_EQ(after.threads, before.threads);
  host.close();

  ASSERT_EQ(server.stop(), 0) << server.errors();
  const nlohmann::json stats = server.final_stats();
  // The killed hosts' whole commands were answered and their partial ones discarded (during the boot,
  // or by the reset of the next host's open), none completed by a later host's bytes. Bytes a killed
  // host wrote that the server had not read yet when the next host opened were dropped unread (the
  // transport's flush at an open, as a closed port's buffer goes): every byte read is accounted for.
  const auto rx = stats.at("rx_bytes").get<std::size_t>();
  EXPECT_LE(rx, written + 4 * patterns.size());
  EXPECT_EQ(stats.at("commands"), static_cast<std::size_t>(mid_reply) + patterns.size()) << stats.dump();
  EXPECT_EQ(stats.at("rx_discarded_boot").get<std::size_t>() + stats.at("rx_discarded_reset").get<std::size_t>() + 4 * stats.at("commands").get<std::size_t>(), rx);
  EXPECT_EQ(stats.at("framing_suspect"), 0);
  EXPECT_EQ(stats.at("resets"), 1 + 1 + 500 + 1) << "power-on, the warm session's, each killed host's, the clean session's open";
}

}  // namespace
}  // namespace hilbench::test
