#include "inprocess_device.hpp"

#include <cmath>
#include <stdexcept>

#include "device/device.hpp"

namespace hilbench {

namespace {
constexpr double kBaudTolerance = 0.03;  // a UART samples mid-bit: about ±4.5 % total mismatch still reads; 3 % is safe
}

InProcessDevice::InProcessDevice(const InProcessDeviceOptions& options) {
  DeviceOptions o;  // no DTR between two boards: nothing here ever opens the port, so nothing resets it
  o.boot_ms = options.boot_ms;
  o.seed = options.seed;
  // Simulated seconds in both time columns: there is no wall clock in this loop.
  device_ = build_device(load_device_spec(options.plant), o, options.record, RecordTimebase{0, 0});
}

InProcessDevice::~InProcessDevice() = default;

void InProcessDevice::power_on(std::int64_t t_ns) {
  device_->plant().reset(static_cast<double>(t_ns) * 1e-9);
  device_->engine().power_on(t_ns);
}

void InProcessDevice::check_line(double line_baud) const {
  const double device_baud = static_cast<double>(device_->engine().baud());
  if (std::abs(line_baud - device_baud) > kBaudTolerance * device_baud) {
    throw std::runtime_error("the controller firmware's UART0 runs at " + std::to_string(std::lround(line_baud)) + " baud, the device (protocol '" +
                             device_->protocol().name + "') at " + std::to_string(device_->engine().baud()) + ": the two boards would read garbage");
  }
}

void InProcessDevice::receive(std::span<const std::uint8_t> burst, std::int64_t t_ns, double line_baud) {
  check_line(line_baud);
  device_->engine().receive(burst, t_ns, t_ns);
}

std::vector<TimedByte> InProcessDevice::advance(std::int64_t t_ns) {
  device_->engine().run_until(t_ns);
  std::vector<TimedByte> out;
  for (const ScheduledByte& b : device_->engine().take_scheduled()) {
    if (b.completes) {
      ++packets_sent_;
      b.completes->reply_done_wall = b.release;
      if (PacketRecorder* recorder = device_->recorder()) recorder->write(*b.completes, !b.lost);
    }
    if (!b.lost) out.push_back({b.value, b.release});
  }
  return out;
}

McuEngine& InProcessDevice::engine() { return device_->engine(); }
const PlantSimulator& InProcessDevice::plant() const { return device_->plant(); }

long InProcessDevice::baud() const { return device_->engine().baud(); }

nlohmann::json InProcessDevice::stats() const {
  const McuCounters& c = device_->engine().counters();
  const PacketRecorder* recorder = device_->recorder();
  return {{"plant", device_->plant_name()},
          {"commands", c.commands},
          {"packets_sent", packets_sent_},
          {"nonfinite_commands", c.nonfinite_commands},
          {"rx_dropped_overflow", c.rx_dropped_overflow},
          {"framing_suspect", c.framing_suspect},
          {"record_rows", recorder ? recorder->rows() : 0},
          {"theta_rad", device_->plant().state().empty() ? 0.0 : device_->plant().state()[0]}};
}

}  // namespace hilbench
