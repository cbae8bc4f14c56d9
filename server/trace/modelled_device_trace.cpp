#include "modelled_device_trace.hpp"

namespace hilbench {

ModelledDeviceTrace::ModelledDeviceTrace(VcdWriter& vcd, const std::string& scope, const TraceSignals& signals, const PlantSimulator& plant)
    : vcd_(vcd) {
  if (signals.has("uart")) {
    rx_.emplace(vcd, scope + ".uart", "rx", "rx_byte");
    tx_.emplace(vcd, scope + ".uart", "tx", "tx_byte");
  }
  if (signals.has("i2c")) i2c_ = vcd.add_wire(scope + ".i2c", "read", 1, 0);
  if (signals.has("plant")) plant_.emplace(vcd, "plant", plant);
}

void ModelledDeviceTrace::plant_at(BenchNs t, const PlantSimulator& plant) {
  if (plant_) plant_->sample(t, plant);
}

// The engine times bytes by their stop bit (8N1: ten bits a frame); the line shows the frame before it.
void ModelledDeviceTrace::received(BenchNs landed, std::uint8_t value, BenchNs byte_time) {
  if (rx_) rx_->frame(landed - byte_time, value, static_cast<double>(byte_time) / 10.0);
}

void ModelledDeviceTrace::sent(BenchNs release, std::uint8_t value, BenchNs byte_time) {
  if (tx_) tx_->frame(release - byte_time, value, static_cast<double>(byte_time) / 10.0);
}

void ModelledDeviceTrace::i2c_read(BenchNs begin, BenchNs end) {
  ++i2c_reads_;
  if (!i2c_) return;
  vcd_.set(*i2c_, begin, 1);
  vcd_.set(*i2c_, end, 0);
}

}  // namespace hilbench
