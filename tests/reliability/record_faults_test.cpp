// --record when things go wrong under it, with a real serve process and a host on its pty: the disk
// fills (a file-size limit set on the running server, RLIMIT_FSIZE: the write that crosses it is cut
// short, then refused, as on a full disk), and the server itself is SIGKILLed. In both, every line on
// disk is whole (the header, the journal's '#' lines, each row with the header's columns and the
// packets numbered without a gap); with the disk full the server says so once and serves on.
// (/dev/full, Recorder.AFullDiskEndsTheRecordAndServingGoesOn, refuses every write whole: it never cuts
// a row, so it cannot show that the record is cut back to its last whole line.)
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/resource.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <thread>

#include "reliability/busy_host.hpp"
#include "support/serial_host.hpp"
#include "support/serve_process.hpp"
#include "support/temp_dir.hpp"
#include "util/csv_table.hpp"

namespace hilbench::test {
namespace {

std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// How a record may end.
enum class Ending {
  whole_line,
  // A whole line, or a line cut where a 4 KiB page of the file ends: Linux checks for a fatal signal
  // between the page-sized pieces of one write(2), so SIGKILL can stop a row's write there and only
  // there. What precedes the cut is still whole lines.
  whole_line_or_cut_at_a_page,
};

// Checks that every line of a record is whole and returns how many packet rows it has: the header line
// and the journal lines are JSON after their prefix, the column line comes second, every row has the
// header's columns and rows number the packets 0, 1, 2, ...
std::size_t whole_rows(const std::filesystem::path& file, Ending ending = Ending::whole_line) {
  std::string text = read_text(file);
  EXPECT_FALSE(text.empty());
  if (text.empty()) return 0;
  if (text.back() != '\n') {
    EXPECT_TRUE(ending == Ending::whole_line_or_cut_at_a_page && text.size() % 4096 == 0)
        << file << " ends inside a line, at byte " << text.size();
    text.erase(text.rfind('\n') + 1);  // the cut row is not a row; the readers name it (too few columns)
    ::testing::Test::RecordProperty("cut_at_a_page", static_cast<int>(read_text(file).size()));
  }
  std::istringstream in(text);
  std::string line;
  std::size_t number = 0, columns = 0, rows = 0;
  while (std::getline(in, line)) {
    ++number;
    if (number == 1) {
      EXPECT_EQ(line.rfind("# hilbench record {", 0), 0u) << line;
      EXPECT_TRUE(nlohmann::json::accept(line.substr(std::string("# hilbench record ").size()))) << "line 1";
      continue;
    }
    if (line.rfind("# in ", 0) == 0) {
      EXPECT_TRUE(nlohmann::json::accept(line.substr(5))) << "journal line " << number << ": " << line;
      continue;
    }
    const std::size_t cells = static_cast<std::size_t>(std::count(line.begin(), line.end(), ',')) + 1;
    if (columns == 0) {
      EXPECT_EQ(line.rfind("packet,boot,", 0), 0u) << "line " << number << " should be the column names: " << line;
      columns = cells;
      continue;
    }
    EXPECT_EQ(cells, columns) << "line " << number << ": " << line;
    EXPECT_EQ(line.substr(0, line.find(',')), std::to_string(rows)) << "line " << number << " numbers its packet";
    if (::testing::Test::HasFailure()) return rows;
    ++rows;
  }
  // The project's own reader takes it (its whole lines).
  const CsvTable table = parse_csv(text, file.string());
  EXPECT_EQ(table.rows.size(), rows);
  return rows;
}

TEST(RecordFaults, TheDiskFillsMidRowTheRecordEndsOnAWholeRowAndServingGoesOn) {
  TempDir dir;
  const auto record = dir / "rec.csv";
  ServeProcess server({"--link", (dir / "dev.tty").string(), "--boot-ms", "50", "--no-realtime", "--record", record.string()});
  SerialHost host(server.link(), 250000);
  open_and_boot(host);
  for (int i = 0; i < 20; ++i) {
    host.write_float(30.0f);
    ASSERT_EQ(host.read(24).size(), 24u);
  }
  // The disk "fills" 20 kB further on: the limit falls inside some line, never on a line's end by design.
  const std::uintmax_t limit = std::filesystem::file_size(record) + 20'000 + 77;
  const rlimit fsize{limit, limit};
  ASSERT_EQ(::prlimit(server.pid(), RLIMIT_FSIZE, &fsize, nullptr), 0) << std::strerror(errno);
  constexpr int kCommands = 400;  // a few hundred bytes a row and a journal line: well past the limit
  int echoed = 0;
  for (int i = 0; i < kCommands; ++i) {
    const float u = 20.0f + 0.1f * static_cast<float>(i);
    host.write(float_bytes(u));
    const auto reply = host.read(24);
    if (reply.size() == 24 && AeroPacket::decode(reply).control == u) ++echoed;
  }
  EXPECT_EQ(echoed, kCommands) << "serving went on after the record ended";
  EXPECT_EQ(server.stop(), 0);
  const nlohmann::json stats = server.final_stats();
  EXPECT_EQ(stats.at("packets_sent"), 1 + 20 + kCommands);
  EXPECT_LE(std::filesystem::file_size(record), limit);
  const std::size_t rows = whole_rows(record);
  EXPECT_EQ(stats.at("record_rows"), rows);
  EXPECT_GT(rows, 20u);
  EXPECT_LT(rows, 1u + 20 + kCommands);
  // Said once, naming the file, the cause and where the record ends.
  const std::string said = "--record " + record.string() + ": File too large; the record ends at row " + std::to_string(rows) + " (serving goes on)";
  EXPECT_NE(server.errors().find(said), std::string::npos) << server.errors();
  EXPECT_EQ(server.errors().find(said), server.errors().rfind("--record ")) << "once: " << server.errors();
}

// The server killed outright at a random moment of a busy session (seeded), ten times: whatever was on
// disk is whole rows (each row is one write(2), made when its packet's last byte has left; a kill lands
// between two writes, or, at the most, cuts one where a page of the file ends).
TEST(RecordFaults, TheServerSigkilledWhileRecordingLeavesOnlyWholeRows) {
  std::mt19937 rng(2024);
  std::uniform_int_distribution<int> replies_before_kill(1, 300);
  for (int round = 0; round < 10; ++round) {
    TempDir dir;
    const auto record = dir / "rec.csv";
    ServeProcess server({"--link", (dir / "dev.tty").string(), "--boot-ms", "50", "--no-realtime", "--record", record.string()});
    const int kill_after = replies_before_kill(rng);
    std::atomic<int> replies{0}, commands{0};
    std::atomic<bool> going{true};
    std::thread host_thread([&] {
      SerialHost host(server.link(), 250000);
      open_and_boot(host);
      while (going) {
        host.write_float(25.0f);
        ++commands;
        if (host.read(24, 1.0).size() != 24) break;  // the server is gone
        ++replies;
      }
    });
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (replies < kill_after && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(std::chrono::microseconds(200));
    ASSERT_GE(replies, kill_after) << "round " << round << ": the host was not served";
    EXPECT_EQ(server.stop(SIGKILL), -1);
    going = false;
    host_thread.join();
    SCOPED_TRACE("round " + std::to_string(round) + ", killed after " + std::to_string(kill_after) + " replies");
    const std::size_t rows = whole_rows(record, Ending::whole_line_or_cut_at_a_page);
    EXPECT_LE(rows, static_cast<std::size_t>(commands) + 1) << "no more rows than packets (the boot packet and one per command)";
    if (HasFailure()) return;
  }
}

}  // namespace
}  // namespace hilbench::test
