// The layers, checked from the source: every `#include "..."` of every file under a top-level folder
// must point into a folder that folder may use. The table below is the architecture; a new folder, or a
// new dependency between folders, is a deliberate edit here, not an accident of an include line.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <vector>

namespace hilbench::test {
namespace {

namespace fs = std::filesystem;
const fs::path kRoot = HILBENCH_SOURCE_DIR;

// What each top-level folder may include (itself always). Lowest layer first.
const std::map<std::string, std::set<std::string>> kAllowed{
    {"core", {}},
    {"control_math", {"core"}},
    {"protocol", {"core"}},
    {"plant", {"core", "control_math"}},
    {"server", {"core", "control_math", "protocol", "plant"}},
    {"clients", {"core", "control_math", "protocol"}},
};

// Inside server/: what each sub-folder may include besides the layers below the server (and itself). The
// data flows one way: a transport carries bytes to the MCU emulation, which drives the plant; a firmware
// emulation never sees a transport, the engine never sees a session. Lowest first.
const std::map<std::string, std::set<std::string>> kServerAllowed{
    {"util", {}},
    {"cli", {}},
    {"faults", {}},
    {"mcu", {"faults", "util"}},                 // the engine: firmware loop, UART timing, packet record
    {"realtime", {"mcu", "util"}},               // the release thread and its clock
    {"transport", {"realtime"}},                 // pty, tty, TCP, in-memory
    {"device", {"faults", "mcu"}},               // DeviceSpec and the one builder
    {"emulated", {"device", "faults", "mcu"}},   // the protocol-level firmwares (one per kind)
    {"control", {"transport"}},                  // the NDJSON control channel's socket
    {"http", {"transport", "util"}},             // the dashboard's server
    {"trace", {"mcu", "util"}},                   // --vcd: the VCD writer and the signals of a device and a plant
    {"serve", {"control", "device", "faults", "http", "mcu", "realtime", "trace", "transport", "util"}},
    {"scenario", {"serve", "device", "faults", "mcu", "transport", "util"}},
    {"rerun", {"device", "mcu", "serve", "util"}},  // a packet record replayed: the device rebuilt, control requests made again
    {"lab", {"control", "device", "http", "realtime", "serve", "transport"}},  // many serve sessions, one control channel and grid
    {"identify", {"device", "emulated", "mcu", "util"}},  // output-error fits of recorded experiments
    {"tap", {"device", "mcu", "realtime", "transport", "util"}},  // a real device's serial line passed through and recorded
    {"simavr", {"cli", "device", "emulated", "faults", "mcu", "realtime", "trace", "transport", "util"}},
    {"commands", {"cli", "control", "device", "emulated", "faults", "http", "identify", "lab", "mcu", "realtime", "rerun", "scenario", "serve", "simavr", "tap",
                  "trace", "transport", "util"}},
};

// The directories an include is looked up in, after the including file's own: the targets' include paths.
const std::vector<fs::path> kIncludeRoots{kRoot, kRoot / "server", kRoot / "clients" / "cpp", kRoot / "tests"};

struct Include {
  fs::path file;    // the including file, relative to the root
  int line = 0;
  std::string text;  // as written
  fs::path target;   // resolved, relative to the root
};

std::string top_folder(const fs::path& relative) { return relative.begin()->string(); }

std::vector<Include> includes_under(const std::string& folder) {
  static const std::regex kInclude(R"re(^\s*#\s*include\s*"([^"]+)")re");
  std::vector<Include> out;
  for (const auto& entry : fs::recursive_directory_iterator(kRoot / folder)) {
    const auto ext = entry.path().extension();
    if (!entry.is_regular_file() || (ext != ".cpp" && ext != ".hpp" && ext != ".h" && ext != ".c")) continue;
    if (folder == "clients" && entry.path().string().find("/firmware/") != std::string::npos) continue;  // AVR sketches
    std::ifstream in(entry.path());
    std::string line;
    int number = 0;
    while (std::getline(in, line)) {
      ++number;
      std::smatch m;
      if (!std::regex_search(line, m, kInclude)) continue;
      Include inc{fs::relative(entry.path(), kRoot), number, m[1].str(), {}};
      std::vector<fs::path> candidates{entry.path().parent_path() / inc.text};
      for (const auto& r : kIncludeRoots) candidates.push_back(r / inc.text);
      for (const auto& c : candidates) {
        if (fs::exists(c)) {
          inc.target = fs::relative(fs::weakly_canonical(c), kRoot);
          break;
        }
      }
      out.push_back(inc);
    }
  }
  return out;
}

TEST(Layering, EveryIncludeResolvesToAProjectFile) {
  for (const auto& [folder, allowed] : kAllowed) {
    for (const Include& inc : includes_under(folder)) {
      // Generated into the build tree (the dashboard's embedded page).
      if (inc.text == "web_assets_data.hpp") continue;
      EXPECT_FALSE(inc.target.empty()) << inc.file.string() << ":" << inc.line << ": #include \"" << inc.text
                                       << "\" is not a file of the project";
    }
  }
}

TEST(Layering, EachFolderIncludesOnlyTheLayersBelowIt) {
  std::size_t checked = 0;
  for (const auto& [folder, allowed] : kAllowed) {
    for (const Include& inc : includes_under(folder)) {
      if (inc.target.empty()) continue;
      ++checked;
      const std::string to = top_folder(inc.target);
      EXPECT_TRUE(to == folder || allowed.contains(to))
          << inc.file.string() << ":" << inc.line << ": " << folder << "/ includes " << inc.target.string() << " (" << to
          << "/), which is not below it";
    }
  }
  EXPECT_GT(checked, 500u) << "the scan found almost no includes: is HILBENCH_SOURCE_DIR right?";
}

// The rules the architecture review found broken, stated on their own so that their message is plain.
TEST(Layering, ClientsNeverIncludeTheServerAndTheServerNeverIncludesClients) {
  for (const std::string folder : {"clients", "server"}) {
    const std::string other = folder == "clients" ? "server" : "clients";
    for (const Include& inc : includes_under(folder)) {
      if (inc.target.empty()) continue;
      EXPECT_NE(top_folder(inc.target), other) << inc.file.string() << ":" << inc.line << ": includes " << inc.target.string();
    }
  }
}

TEST(Layering, InsideTheServerEachFolderIncludesOnlyTheFoldersBelowIt) {
  for (const auto& entry : fs::directory_iterator(kRoot / "server")) {
    if (!entry.is_directory()) continue;
    EXPECT_TRUE(kServerAllowed.contains(entry.path().filename().string()))
        << "server/" << entry.path().filename().string() << "/ is not in the layering table: place it (kServerAllowed)";
  }
  std::size_t checked = 0;
  for (const Include& inc : includes_under("server")) {
    if (inc.target.empty() || top_folder(inc.target) != "server") continue;
    const auto from = std::next(inc.file.begin()), to = std::next(inc.target.begin());
    if (std::next(from) == inc.file.end() || std::next(to) == inc.target.end()) continue;  // server/main.cpp, server/*.hpp
    const std::string from_folder = from->string(), to_folder = to->string();
    if (from_folder == to_folder) continue;
    ++checked;
    const auto rule = kServerAllowed.find(from_folder);
    EXPECT_TRUE(rule != kServerAllowed.end() && rule->second.contains(to_folder))
        << inc.file.string() << ":" << inc.line << ": server/" << from_folder << "/ includes " << inc.target.string() << " (server/"
        << to_folder << "/), which is not below it";
  }
  EXPECT_GT(checked, 50u) << "the scan found few cross-folder includes in server/";
}

}  // namespace
}  // namespace hilbench::test
