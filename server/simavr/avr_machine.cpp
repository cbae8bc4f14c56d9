#include "avr_machine.hpp"

#include <cstdarg>
#include <cstdio>
#include <iostream>
#include <mutex>

#include "core/config_error.hpp"
#include "simavr.hpp"

namespace hilbench {

namespace {

// simavr logs through one global hook. Errors are kept (the crash message quotes the last one) and
// printed with a prefix; simavr's chatter below warnings is dropped.
std::mutex log_mutex;
std::string last_log;  // guarded by log_mutex

void simavr_logger(avr_t* avr, const int level, const char* format, va_list ap) {
  (void)avr;
  if (level > LOG_WARNING) return;
  char text[512];
  std::vsnprintf(text, sizeof text, format, ap);
  std::string line(text);
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.pop_back();
  if (line.empty()) return;
  {
    std::lock_guard lock(log_mutex);
    last_log = line;
  }
  std::cerr << "simavr: " << line << "\n";
}

// Wall-clock sleeping is the runner's business (it paces or runs in lockstep): a sleeping AVR just skips
// ahead to its next timer event, which simavr does after this returns.
void no_wall_sleep(avr_t* avr, avr_cycle_count_t how_long) { (void)avr, (void)how_long; }

std::string last_simavr_message() {
  std::lock_guard lock(log_mutex);
  return last_log;
}

}  // namespace

#if defined(HILBENCH_ASAN)
// simavr (not instrumented, not ours) keeps some allocations of an avr_t (IRQ tables, peripheral
// buffers) until process exit; avr_terminate() does not free them. LeakSanitizer would fail every run of
// the sanitizer build at exit for that, so leaks allocated inside libsimavr only are suppressed. Our own
// code stays fully checked.
extern "C" const char* __lsan_default_suppressions() { return "leak:libsimavr.so\n"; }  // NOLINT
// ... and without the "Suppressions used" table at every exit (it would follow the error message).
extern "C" const char* __lsan_default_options() { return "print_suppressions=0"; }  // NOLINT
#endif

AvrMachine::AvrMachine(const AvrImage& image, const std::string& mcu, std::uint32_t frequency_hz)
    : mcu_(mcu), frequency_(frequency_hz) {
  avr_global_logger_set(simavr_logger);
  avr_ = avr_make_mcu_by_name(mcu.c_str());
  if (avr_ == nullptr) {
    throw ConfigError("--mcu " + mcu + ": simavr does not know this MCU (e.g. atmega328p, atmega168, atmega2560, attiny85)");
  }
  if (!image.built_for_mcu.empty() && image.built_for_mcu != mcu) {
    std::free(avr_);
    avr_ = nullptr;
    throw ConfigError(image.file.string() + ": built for " + image.built_for_mcu + " (its avr-gcc device note), but --mcu is " + mcu);
  }
  if (avr_init(avr_) != 0) {
    std::free(avr_);
    avr_ = nullptr;
    throw ConfigError("--mcu " + mcu + ": simavr could not initialise this MCU");
  }
  avr_->frequency = frequency_hz;
  avr_->log = LOG_WARNING;
  avr_->sleep = no_wall_sleep;
  // The Uno runs at 5 V: AVCC is the ADC reference for analogRead() with the DEFAULT reference.
  avr_->vcc = 5000;
  avr_->avcc = 5000;
  avr_->aref = 5000;
  flash_bytes_ = avr_->flashend + 1;
  if (image.flash.size() > flash_bytes_) {
    const auto size = image.flash.size();
    avr_terminate(avr_);
    std::free(avr_);
    avr_ = nullptr;
    throw ConfigError(image.file.string() + ": " + std::to_string(size) + " bytes do not fit the " + std::to_string(flash_bytes_) +
                      " bytes of " + mcu + " flash (wrong --mcu?)");
  }
  // avr_loadcode copies the bytes; the vector stays ours.
  std::vector<std::uint8_t> code = image.flash;
  avr_loadcode(avr_, code.data(), static_cast<std::uint32_t>(code.size()), 0);
  avr_->codeend = static_cast<std::uint32_t>(code.size());
  avr_->pc = 0;
}

AvrMachine::~AvrMachine() {
  if (avr_ == nullptr) return;
  avr_terminate(avr_);
  std::free(avr_);
}

std::uint64_t AvrMachine::cycles() const { return cycles_before_reset_ + avr_->cycle; }

std::int64_t AvrMachine::now_ns() const {
  const std::uint64_t c = cycles();
  const std::uint64_t whole = c / frequency_;
  const std::uint64_t part = c % frequency_;
  return static_cast<std::int64_t>(whole * 1'000'000'000ULL + part * 1'000'000'000ULL / frequency_) + held_ns_;
}

void AvrMachine::reset() {
  const std::uint64_t before = avr_->cycle;
  avr_reset(avr_);
  // Some simavr versions restart the cycle counter at reset, others keep it.
  if (avr_->cycle < before) cycles_before_reset_ += before - avr_->cycle;
}

void AvrMachine::step() {
  const int state = avr_run(avr_);
  if (state == cpu_Done) {
    throw AvrCrash("the firmware stopped (it slept with interrupts disabled, or returned from main) at PC 0x" +
                   [&] { char b[16]; std::snprintf(b, sizeof b, "%04x", static_cast<unsigned>(avr_->pc)); return std::string(b); }());
  }
  if (state == cpu_Crashed) {
    const std::string why = last_simavr_message();
    throw AvrCrash("the firmware crashed in simavr" + (why.empty() ? std::string() : ": " + why));
  }
}

}  // namespace hilbench
