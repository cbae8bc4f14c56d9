#include "device_options.hpp"

#include <stdexcept>

namespace hilbench {

const std::vector<DeviceOptionInfo>& device_option_catalogue() {
  static const std::vector<DeviceOptionInfo> catalogue{
      {DeviceOption::i2c_read_us, "i2c_read_us", "--i2c-us", "the angle sensor's I2C read duration, us"},
      {DeviceOption::i2c_jitter, "i2c_jitter", "--i2c-jitter", "the distribution of the I2C read duration (SPEC)"},
      {DeviceOption::pwm, "pwm", "--pwm", "percent -> PWM: saturate (the seed's text) or avr (the published sketch's wrap-around)"},
      {DeviceOption::loop_jitter, "loop_jitter", "--loop-jitter", "delay from a command's last byte to loop() noticing it (SPEC)"},
      {DeviceOption::reset_on_open, "reset_on_open", "--no-reset-on-open", "whether a host opening the port resets the MCU"},
  };
  return catalogue;
}

const DeviceOptionInfo& device_option_info(DeviceOption option) {
  for (const auto& info : device_option_catalogue()) {
    if (info.option == option) return info;
  }
  throw std::logic_error("device option without a catalogue entry");
}

std::vector<DeviceOption> DeviceOptions::given() const {
  std::vector<DeviceOption> out;
  if (i2c_read_us) out.push_back(DeviceOption::i2c_read_us);
  if (i2c_jitter) out.push_back(DeviceOption::i2c_jitter);
  if (pwm) out.push_back(DeviceOption::pwm);
  if (loop_jitter) out.push_back(DeviceOption::loop_jitter);
  if (reset_on_open) out.push_back(DeviceOption::reset_on_open);
  return out;
}

}  // namespace hilbench
