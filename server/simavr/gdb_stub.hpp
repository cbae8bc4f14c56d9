#pragma once
// `hilbench firmware --gdb PORT`: simavr's own GDB remote stub (sim_gdb.c) on the simulated AVR, for
// avr-gdb's `target remote`. simavr 1.6 binds its stub to every interface and cannot say which port 0
// gave it; a debugger port that anyone on the network may open would let them rewrite the flash, so
// the stub's listening socket is replaced (dup2, same descriptor) with one of ours bound to 127.0.0.1
// (or the address given), whose port we can read back. The rest is simavr's: breakpoints, watchpoints,
// stepping, memory and register access, and its per-instruction check for them (the cost of --gdb).
//
// Halted (--gdb-wait, a breakpoint, a step, Ctrl-C) simavr executes nothing: the MCU's time stands
// still. The runner decides what the world does meanwhile (firmware_runner.cpp).
#include <cstdint>
#include <string>

struct avr_t;

namespace hilbench {

class GdbStub {
 public:
  // `endpoint`: "PORT" or "HOST:PORT" (port 0: a free one). `wait`: the MCU starts halted until a
  // debugger attaches and continues. ConfigError when the address cannot be bound.
  GdbStub(avr_t* avr, const std::string& endpoint, bool wait);
  ~GdbStub();
  GdbStub(const GdbStub&) = delete;
  GdbStub& operator=(const GdbStub&) = delete;

  [[nodiscard]] const std::string& address() const { return address_; }  // "127.0.0.1:PORT"
  [[nodiscard]] bool halted() const;
  // Halted: answers the debugger for up to `timeout_us` (returns early on its traffic).
  void serve(std::uint32_t timeout_us);

 private:
  avr_t* avr_;
  std::string address_;
};

}  // namespace hilbench
