// hilbench rerun on records made here by a real serve session (lockstep, in-process host): a record
// reruns identically, with control requests, faults and a reset in it; every change to a packet, a
// missing row, another plant, a changed preset file and a damaged header are each named.
#include <gtest/gtest.h>

#include <boost/asio/io_context.hpp>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

#include "core/config_error.hpp"
#include "rerun/record_rerun.hpp"
#include "serve/serve_session.hpp"
#include "support/device_files.hpp"
#include "support/run_process.hpp"
#include "support/temp_dir.hpp"
#include "transport/memory_transport.hpp"

namespace hilbench::test {
namespace {

std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A lockstep session of `plant` with a host sending `commands` commands (a ramp), and, part way (the
// AeroShield), a tap, a loop-jitter fault on and off and a reset through the control handler; the record
// is written to `file`.
void record_run(const std::filesystem::path& file, const std::string& plant = "aeroshield", int commands = 150) {
  const bool edits = plant == "aeroshield";
  boost::asio::io_context io;
  ServeOptions options;
  options.plant = plant;
  options.clock = ClockMode::lockstep;
  options.ts_s = 0.01;
  options.device.seed = 42;
  options.device.boot_ms = 50;
  options.realtime = false;
  options.record = file.string();
  auto transport = std::make_unique<MemoryTransport>();
  MemoryTransport* line = transport.get();
  ServeSession session(io, options, std::move(transport));
  (void)session.start();
  line->host_open(0);
  (void)line->host_take();
  for (int k = 0; k < commands; ++k) {
    const float u = 20.0f + 0.2f * static_cast<float>(k);
    std::uint8_t b[4];
    std::memcpy(b, &u, 4);
    line->host_write(b, 0);
    (void)line->host_take();
    if (!edits) continue;
    if (k == 40) (void)session.control({{"cmd", "tap"}, {"dtheta", 1.5}});
    if (k == 60) (void)session.control({{"cmd", "fault"}, {"name", "loop_jitter"}, {"spec", "uniform:0:400"}});
    if (k == 90) (void)session.control({{"cmd", "clear"}, {"name", "loop_jitter"}});
    if (k == 100) (void)session.control({{"cmd", "reset"}});
  }
  session.stop();
}

// The record's text with the cell `column` of the row of packet `packet` replaced by edit(old).
std::string edit_cell(const std::string& text, std::uint64_t packet, const std::string& column,
                      const std::function<std::string(const std::string&)>& edit) {
  std::istringstream in(text);
  std::string line, out;
  std::vector<std::string> header;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] != '#') {
      std::vector<std::string> cells;
      std::stringstream cs(line);
      std::string cell;
      while (std::getline(cs, cell, ',')) cells.push_back(cell);
      if (line.back() == ',') cells.emplace_back();
      if (header.empty()) {
        header = cells;
      } else if (cells.front() == std::to_string(packet)) {
        const auto c = static_cast<std::size_t>(std::find(header.begin(), header.end(), column) - header.begin());
        cells.at(c) = edit(cells.at(c));
        line.clear();
        for (std::size_t i = 0; i < cells.size(); ++i) line += (i ? "," : "") + cells[i];
      }
    }
    out += line + "\n";
  }
  return out;
}

RerunReport rerun_file(const std::filesystem::path& file, const RerunOptions& options = {}) {
  return rerun_record(read_record_file(file), options);
}

TEST(Rerun, LockstepRecordWithControlRequestsFaultsAndAResetRerunsIdentically) {
  TempDir dir;
  record_run(dir / "rec.csv");
  const RecordFile record = read_record_file(dir / "rec.csv");
  EXPECT_EQ(record.header.plant, "aeroshield");
  EXPECT_EQ(record.header.options.seed, 42u);
  EXPECT_DOUBLE_EQ(record.header.options.lockstep_ts_s, 0.01);
  std::size_t edits = 0, resets = 0;
  for (const auto& e : record.journal) {
    edits += e.input.kind == EngineInput::Kind::edit;
    resets += e.input.kind == EngineInput::Kind::reset;
  }
  EXPECT_EQ(edits, 4u);  // tap, fault, clear, reset (the request; the engine's reset is its own input)
  EXPECT_EQ(resets, 1u);
  const RerunReport report = rerun_file(dir / "rec.csv");
  EXPECT_TRUE(report.identical()) << report.to_json().dump();
  EXPECT_EQ(report.packets_compared, record.table.rows.size());
  EXPECT_GT(report.packets_compared, 150u);  // boot packets, the commands' replies, the reset's boot packet
}

TEST(Rerun, EveryPresetKindRerunsIdentically) {
  for (const char* plant : {"furuta-seed000", "furuta-seed001", "furuta-seed004"}) {
    TempDir dir;
    record_run(dir / "rec.csv", plant, 60);
    const RerunReport report = rerun_file(dir / "rec.csv");
    EXPECT_TRUE(report.identical()) << plant << ": " << report.to_json().dump();
    EXPECT_GT(report.packets_compared, 60u) << plant;
  }
}

TEST(Rerun, AChangedTelemetryByteIsNamedByPacketByteAndField) {
  TempDir dir;
  record_run(dir / "rec.csv");
  // Byte 4 of the AeroShield packet is the first of the float 'output' (the angle in deg).
  const std::string text = edit_cell(read_text(dir / "rec.csv"), 77, "tx_hex", [](std::string hex) {
    hex[8] = hex[8] == '0' ? '1' : '0';
    return hex;
  });
  const RerunReport report = rerun_file(dir.write("bad.csv", text));
  ASSERT_FALSE(report.identical());
  EXPECT_EQ(report.first->packet, 77u);
  EXPECT_EQ(report.first->field, "tx_hex byte 4 (field output)");
  EXPECT_NE(report.first->recorded, report.first->rerun);
  EXPECT_EQ(report.packets_differing, 1u);
}

TEST(Rerun, AChangedRecordedValueFailsUnlessWithinItsTolerance) {
  TempDir dir;
  record_run(dir / "rec.csv");
  const std::string text = edit_cell(read_text(dir / "rec.csv"), 50, "theta_true_rad", [](const std::string& v) {
    return format_number(std::stod(v) + 1e-9);
  });
  const auto file = dir.write("nudged.csv", text);
  const RerunReport exact = rerun_file(file);
  ASSERT_FALSE(exact.identical());
  EXPECT_EQ(exact.first->field, "theta_true_rad");
  RerunOptions loose;
  loose.field_tolerance["theta_true_rad"] = 1e-6;
  const RerunReport within = rerun_file(file, loose);
  EXPECT_TRUE(within.identical()) << within.to_json().dump();
  EXPECT_EQ(within.within_tolerance, 1u);
  RerunOptions misspelt;
  misspelt.field_tolerance["theta_rad"] = 1e-6;
  EXPECT_THROW((void)rerun_file(file, misspelt), ConfigError);
}

TEST(Rerun, ADeletedRowIsAPacketTheRecordLacks) {
  TempDir dir;
  record_run(dir / "rec.csv");
  std::istringstream in(read_text(dir / "rec.csv"));
  std::string line, out;
  while (std::getline(in, line)) {
    if (line.rfind("30,", 0) == 0) continue;
    out += line + "\n";
  }
  const RerunReport report = rerun_file(dir.write("gap.csv", out));
  ASSERT_FALSE(report.identical());
  EXPECT_EQ(report.first->packet, 30u);
  EXPECT_EQ(report.first->field, "row");
}

TEST(Rerun, ARecordOfAnotherPlantIsRefused) {
  TempDir dir;
  record_run(dir / "rec.csv");
  RerunOptions other;
  other.plant = "furuta-seed000";
  try {
    (void)rerun_file(dir / "rec.csv", other);
    FAIL() << "a record of aeroshield rerun on furuta-seed000";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("recorded with plant 'aeroshield'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("another plant"), std::string::npos) << e.what();
  }
}

TEST(Rerun, APlantFileChangedSinceTheRecordIsRefused) {
  TempDir dir;
  const std::string plant = edited_preset(dir, "aeroshield", {});
  record_run(dir / "rec.csv", plant, 20);
  EXPECT_TRUE(rerun_file(dir / "rec.csv").identical());
  (void)edited_preset(dir, "aeroshield", {.plant = [](nlohmann::json& p) { p["params"]["viscous_c"] = 0.5; }});
  try {
    (void)rerun_file(dir / "rec.csv");
    FAIL() << "a changed plant file was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("changed since"), std::string::npos) << e.what();
  }
  (void)edited_preset(dir, "aeroshield", {.device = [](nlohmann::json& d) { d["uart"]["loop_period_us"] = 20.0; }});
  try {
    (void)rerun_file(dir / "rec.csv");
    FAIL() << "a changed device file was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("the MCU side changed since"), std::string::npos) << e.what();
  }
}

TEST(Rerun, ARecordWithoutItsHeaderOrWithAnIncompleteOneIsRefusedSayingWhatIsMissing) {
  TempDir dir;
  record_run(dir / "rec.csv", "aeroshield", 10);
  const std::string text = read_text(dir / "rec.csv");
  const std::size_t first_newline = text.find('\n');
  try {
    (void)read_record_file(dir.write("bare.csv", text.substr(first_newline + 1)));
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("bare.csv:1: not a packet record with a header"), std::string::npos) << e.what();
  }
  nlohmann::json header = nlohmann::json::parse(text.substr(std::strlen(PacketRecorder::kHeaderPrefix), first_newline - std::strlen(PacketRecorder::kHeaderPrefix)));
  header.erase("plant_hash");
  header["options"].erase("seed");
  try {
    (void)read_record_file(dir.write("partial.csv", PacketRecorder::kHeaderPrefix + header.dump() + text.substr(first_newline)));
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("lacks what a rerun needs: plant_hash, options.seed"), std::string::npos) << e.what();
  }
}

TEST(Rerun, ADamagedJournalLineIsNamedByItsLine) {
  TempDir dir;
  record_run(dir / "rec.csv", "aeroshield", 10);
  std::string text = read_text(dir / "rec.csv");
  const std::size_t at = text.find("\"kind\":\"rx_lockstep\"");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, std::strlen("\"kind\":\"rx_lockstep\""), "\"kind\":\"teleport\"");
  const std::size_t line = static_cast<std::size_t>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n')) + 1;
  try {
    (void)read_record_file(dir.write("bad.csv", text));
    FAIL();
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("bad.csv:" + std::to_string(line) + ": in.kind: unknown input 'teleport'"), std::string::npos) << what;
  }
}

// Found by tests/fuzz/fuzz_rerun_record: a row's tx_hex that is not hex escaped the comparison as
// "error: stoul", and a header "source" that is not a string as nlohmann's type_error.
TEST(Rerun, ADamagedRowOrHeaderValueIsAConfigErrorNamingIt) {
  TempDir dir;
  record_run(dir / "rec.csv", "aeroshield", 10);
  const std::string text = read_text(dir / "rec.csv");
  try {
    (void)rerun_file(dir.write("hex.csv", edit_cell(text, 3, "tx_hex", [](const std::string& s) { return "zz" + s.substr(2); })));
    FAIL() << "a tx_hex cell that is not hex was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(": column 'tx_hex': 'z' is not a hex digit"), std::string::npos) << e.what();
  }
  const std::size_t first_newline = text.find('\n');
  nlohmann::json header = nlohmann::json::parse(text.substr(std::strlen(PacketRecorder::kHeaderPrefix), first_newline - std::strlen(PacketRecorder::kHeaderPrefix)));
  header["source"] = 7;
  const auto odd = dir.write("source.csv", PacketRecorder::kHeaderPrefix + header.dump() + text.substr(first_newline));
  try {
    (void)read_record_file(odd);  // a ConfigError, or read as not a tap record; nothing else may escape
  } catch (const ConfigError&) {
  }
  // An epoch past what int64 nanoseconds hold was converted before it was checked (undefined; found by
  // fuzz_rerun_record): now named.
  header = nlohmann::json::parse(text.substr(std::strlen(PacketRecorder::kHeaderPrefix), first_newline - std::strlen(PacketRecorder::kHeaderPrefix)));
  header["wall_epoch_ns"] = 2.8e54;
  try {
    (void)read_record_file(dir.write("epoch.csv", PacketRecorder::kHeaderPrefix + header.dump() + text.substr(first_newline)));
    FAIL() << "an epoch of 2.8e54 ns was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("wall_epoch_ns"), std::string::npos) << e.what();
  }
}

// A difference quotes the record's cell, whatever its bytes: `rerun --json` threw while printing a cell
// that is not UTF-8 ("error: [json.exception.type_error.316]", no report; found by fuzz_rerun_record).
TEST(Rerun, JsonReportOfACellThatIsNotUtf8IsPrinted) {
  TempDir dir;
  record_run(dir / "rec.csv", "aeroshield", 10);
  const auto file = dir.write("bytes.csv", edit_cell(read_text(dir / "rec.csv"), 3, "theta_true_rad", [](const std::string&) { return "\xff\xfe"; }));
  const ProcessResult r = run_hilbench({"rerun", file.string(), "--json"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const std::string first_line = r.out.substr(0, r.out.find('\n'));
  ASSERT_TRUE(nlohmann::json::accept(first_line)) << r.out << r.err;
  EXPECT_EQ(nlohmann::json::parse(first_line)["first_difference"]["field"], "theta_true_rad") << first_line;
}

TEST(Recorder, AFullDiskEndsTheRecordAndServingGoesOn) {
  // /dev/full takes the open and refuses every write with ENOSPC, as a full disk does.
  if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  boost::asio::io_context io;
  ServeOptions options;
  options.clock = ClockMode::lockstep;
  options.ts_s = 0.01;
  options.device.boot_ms = 50;
  options.realtime = false;
  options.record = "/dev/full";
  auto transport = std::make_unique<MemoryTransport>();
  MemoryTransport* line = transport.get();
  ServeSession session(io, options, std::move(transport));
  (void)session.start();
  line->host_open(0);
  (void)line->host_take();
  for (int k = 0; k < 20; ++k) {
    const float u = 30.0f;
    std::uint8_t b[4];
    std::memcpy(b, &u, 4);
    line->host_write(b, 0);
    EXPECT_EQ(line->host_take().size(), 24u) << "command " << k;
  }
  const nlohmann::json stats = session.stats_json();
  EXPECT_EQ(stats.at("packets_sent"), 21u);
  EXPECT_EQ(stats.at("record_rows"), 0u);
}

// Found by fuzz_rerun_record: a Balboa running the report's sketch, listened to for 5.6 hours of device
// time, integrates its gyro angle past INT32_MAX millidegrees. On the AVR the sketch's long wraps; the
// emulation added it as a C++ int32_t, undefined behaviour that UBSan stops on (the sanitizer build's
// hilbench then exits with its report). The rerun reproduces the record (no packets: a listening host).
// It takes 5 s here and a minute under the sanitizers, which is why the fuzz harness skips records this
// long and this test holds the case.
TEST(Rerun, ABalboaListenedToForHoursWrapsItsAngleAsTheDeviceDoes) {
  const auto record = std::filesystem::path(source_dir()) / "tests" / "fuzz" / "corpus" / "fuzz_rerun_record" /
                      "regress-balboa-text-angle-wraps-after-hours.csv";
  const ProcessResult r = run_hilbench({"rerun", record.string()});
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("0 packets identical"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace hilbench::test
