#pragma once
// A packet record read back for a rerun: its header (device/record_header.hpp), its journal of engine
// inputs in order (mcu/engine_input.hpp) and its packet rows. Every problem is a ConfigError naming the
// file and the line: a record without the header (made before records had one, or not by hilbench), a
// journal line that does not parse, a row that is not a row of this header.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "device/record_header.hpp"
#include "mcu/engine_input.hpp"
#include "util/csv_table.hpp"

namespace hilbench {

struct JournalEntry {
  EngineInput input;
  std::size_t line = 0;
};

struct RecordFile {
  std::filesystem::path file;
  RecordHeader header;
  std::vector<JournalEntry> journal;
  CsvTable table;  // the packet rows (header: PacketRecorder::header())
};

[[nodiscard]] RecordFile read_record_file(const std::filesystem::path& file);

}  // namespace hilbench
