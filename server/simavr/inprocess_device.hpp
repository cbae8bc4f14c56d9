#pragma once
// The device a controller firmware talks to with `--in-process`: the same plant and MCU emulation as
// `hilbench serve` builds (PlantSimulator + McuEngine with the protocol's firmware), on simavr's clock
// instead of the wall. The controller's bytes enter the device's receiver at the simulated instants
// they leave its UART; the device's bytes reach the controller's receiver at the instants their stop
// bits complete. One clock for both boards, so a run is deterministic and as fast as simavr, with the
// controller's own millis() schedule intact. The boards are wired TX to RX, no DTR: both power on
// together and nothing resets the device afterwards.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "uart_bridge.hpp"

namespace hilbench {

class Device;
class McuEngine;
class PlantSimulator;

struct InProcessDeviceOptions {
  std::string plant = "aeroshield";
  std::uint64_t seed = 1;
  double boot_ms = 2000.0;          // as `serve --boot-ms`
  std::filesystem::path record;     // as `serve --record`; empty: none
};

class InProcessDevice {
 public:
  explicit InProcessDevice(const InProcessDeviceOptions& options);
  ~InProcessDevice();
  InProcessDevice(const InProcessDevice&) = delete;
  InProcessDevice& operator=(const InProcessDevice&) = delete;

  void power_on(std::int64_t t_ns);
  // Bytes the controller's UART sent back to back, the first beginning at t_ns, on a line at `line_baud`
  // (the controller's own UART speed): a device at another speed is refused with both speeds named, as
  // it would read garbage.
  void receive(std::span<const std::uint8_t> burst, std::int64_t t_ns, double line_baud);
  // Runs the device up to t_ns; returns every byte it has scheduled since, timed when complete.
  std::vector<TimedByte> advance(std::int64_t t_ns);
  // Throws (both speeds named) unless a line at `line_baud` carries the device's bytes: two UARTs more
  // than a few percent apart read garbage.
  void check_line(double line_baud) const;

  [[nodiscard]] long baud() const;
  // For --vcd: the engine to attach a trace to, and the plant it drives.
  [[nodiscard]] McuEngine& engine();
  [[nodiscard]] const PlantSimulator& plant() const;
  [[nodiscard]] nlohmann::json stats() const;

 private:
  std::unique_ptr<Device> device_;
  std::uint64_t packets_sent_ = 0;
};

}  // namespace hilbench
