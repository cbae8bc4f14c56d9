#pragma once
#include <gtest/gtest.h>

#include <cstdlib>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "support/serial_host.hpp"
#include "support/serve_process.hpp"
#include "support/temp_dir.hpp"
#include "lab_as_serve.hpp"

namespace hilbench::test {

// A server on a pty in a private directory, booting in 50 ms so tests do not wait two seconds per open.
// With HILBENCH_SERVE_TESTS_AS_LAB=SEAT in the environment (CTest's LabSeat.* runs), the same tests run
// against seat SEAT of a four-seat mixed lab instead (lab_as_serve.hpp).
class ServeTest : public ::testing::Test {
 protected:
  void start(std::vector<std::string> extra = {}) {
    if (const char* seat = std::getenv("HILBENCH_SERVE_TESTS_AS_LAB")) {
      server_ = std::make_unique<ServeProcess>(ServeProcess::lab({lab_file_for(dir_, seat, extra).string(), "--no-realtime"}, seat));
      return;
    }
    std::vector<std::string> args{"--link", (dir_ / "dev.tty").string(), "--boot-ms", "50", "--no-realtime"};
    args.insert(args.end(), extra.begin(), extra.end());
    server_ = std::make_unique<ServeProcess>(args);
  }
  std::unique_ptr<SerialHost> open_host(long baud = 250000) { return std::make_unique<SerialHost>(server_->link(), baud); }
  static std::vector<std::uint8_t> float_bytes(float f) {
    std::vector<std::uint8_t> b(4);
    std::memcpy(b.data(), &f, 4);
    return b;
  }
  AeroPacket exchange(SerialHost& host, float u) {
    host.write_float(u);
    return AeroPacket::decode(host.read(24));
  }

  TempDir dir_;
  std::unique_ptr<ServeProcess> server_;
};

}  // namespace hilbench::test
