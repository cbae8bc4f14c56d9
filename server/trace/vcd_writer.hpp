#pragma once
// A Value Change Dump (IEEE 1364 §18) on simulated time, written by us rather than with simavr's
// avr_vcd: that one can only trace simavr IRQs (not the plant, not our modelled UART or TWI bus) and
// writes real numbers as integers, while the bench wants the pins, the buses and the physics in one
// file on one clock. Wires of 1..64 bits and 64-bit reals, nested scopes ("mcu.uart0"), timescale 1 ns.
//
// The bench reports changes out of order: simavr's peripherals at the MCU's present, the protocol-level
// device ahead of it (its loop iteration is computed eagerly), a UART frame's bits into its future. So
// changes are held in a time-ordered buffer and written once they are older than the newest change
// reported minus a margin (1 s of simulated time, far more than any of those look-aheads); a change that
// still arrives behind what was written is placed at the last written instant and counted (late()).
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace hilbench {

class VcdWriter {
 public:
  using Id = std::size_t;
  static constexpr std::int64_t kReorderMarginNs = 1'000'000'000;

  // Opens (truncates) the file at once, so an unwritable path is refused before the run starts:
  // ConfigError naming `option` (e.g. "--vcd") and the path.
  VcdWriter(const std::filesystem::path& file, const std::string& option);
  ~VcdWriter();  // flushes every buffered change and closes the file
  VcdWriter(const VcdWriter&) = delete;
  VcdWriter& operator=(const VcdWriter&) = delete;

  // Declarations, before the first change: scope "a.b" nests b in a. `initial` is the value at time 0.
  Id add_wire(const std::string& scope, const std::string& name, int width, std::uint64_t initial = 0);
  Id add_real(const std::string& scope, const std::string& name, double initial = 0.0);

  void set(Id id, std::int64_t t_ns, std::uint64_t value);
  void set_real(Id id, std::int64_t t_ns, double value);

  // Writes every buffered change and the end time; later changes are refused (logic_error).
  void close(std::int64_t end_ns);

  [[nodiscard]] std::uint64_t changes() const { return changes_; }
  [[nodiscard]] std::uint64_t late() const { return late_; }
  [[nodiscard]] const std::filesystem::path& file() const { return file_; }

 private:
  struct Var {
    std::string scope, name, code;
    int width = 1;  // 0: real
    std::uint64_t initial = 0;
    double initial_real = 0.0;
    bool written = false;  // last_* hold the value last in the file
    std::uint64_t last = 0;
    double last_real = 0.0;
  };
  struct Change {
    Id id;
    std::uint64_t value;
    double real;
  };
  Id declare(Var v);
  void queue(std::int64_t t_ns, Change c);
  void write_header();
  void write_until(std::int64_t t_ns);  // writes buffered changes before t_ns
  void write_value(Var& v, const Change& c);
  void put(const std::string& text);

  std::filesystem::path file_;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> out_;
  std::vector<Var> vars_;
  std::multimap<std::int64_t, Change> pending_;  // equal times keep their reporting order
  bool header_written_ = false;
  bool closed_ = false;
  std::int64_t written_until_ = 0;  // every change before this instant is in the file
  std::int64_t last_stamp_ = -1;    // the last #time line written
  std::int64_t newest_ = 0;
  std::uint64_t changes_ = 0, late_ = 0;
};

}  // namespace hilbench
