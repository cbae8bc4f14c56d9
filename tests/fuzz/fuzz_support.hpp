#pragma once
// What every libFuzzer harness shares (tests/fuzz/fuzz_*.cpp, docs/reliability.md "Fuzzing"):
//  - the verdict on an input: a ConfigError (or a command's UsageError) is the bench refusing bad input
//    cleanly, which is the point; any other exception escaping the real code, or a broken invariant the
//    harness checks, is a finding: it is printed and the process aborts, so libFuzzer saves the input;
//  - a scratch directory for the loaders that read a path: one per process, its files rewritten for
//    every input and removed at exit, so a run leaves nothing behind however many inputs it tries;
//  - quiet C++ streams: the code under test prints warnings (a host at the wrong speed, ...) to std::cerr
//    and commands print their results to std::cout; a million inputs would bury libFuzzer's own lines.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>

namespace hilbench::fuzz {

// The fuzz input as bytes and as text.
[[nodiscard]] inline std::span<const std::uint8_t> bytes(const std::uint8_t* data, std::size_t size) { return {data, size}; }
[[nodiscard]] inline std::string text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// Prints "fuzz finding (SURFACE): WHAT" and aborts.
[[noreturn]] void finding(std::string_view surface, std::string_view what);

// Runs `body`; a ConfigError or cli::UsageError is a clean refusal (returns false), anything else that
// escapes is a finding. Returns true when the body finished normally.
template <class Body>
bool refused_cleanly_or_ran(std::string_view surface, Body&& body);

// The process's scratch directory; write() replaces NAME there with `contents` and returns its path.
class Scratch {
 public:
  static Scratch& instance();
  std::filesystem::path write(const std::string& name, std::string_view contents);
  [[nodiscard]] const std::filesystem::path& dir() const { return dir_; }

 private:
  Scratch();
  ~Scratch();
  std::filesystem::path dir_;
};

// std::cout and std::cerr to nowhere (libFuzzer prints through C stdio and the sanitizers' own writes).
void silence_streams();

// Inside a catch block: whether the exception in flight is a clean refusal (ConfigError, UsageError).
[[nodiscard]] bool in_flight_is_clean_refusal();
// Inside a catch block: reports the exception in flight (its type and message) as a finding.
[[noreturn]] void unexpected_exception(std::string_view surface);

template <class Body>
bool refused_cleanly_or_ran(std::string_view surface, Body&& body) {
  try {
    body();
    return true;
  } catch (...) {
    if (in_flight_is_clean_refusal()) return false;
    unexpected_exception(surface);
  }
}

}  // namespace hilbench::fuzz
