#pragma once
// JSON written for a reader: a control channel line, a dashboard message, frame or /info, a command's JSON
// output (rerun --json). A string that is not valid UTF-8 (a client's own bytes quoted in a parse error, a
// record's cell quoted in a difference, a file name that is not UTF-8) is written with U+FFFD in place of
// each bad byte, instead of the exception nlohmann's dump() throws, which would escape the I/O loop and
// end the server (found by tests/fuzz/fuzz_control and fuzz_rerun_record).
#include <string>

#include <nlohmann/json.hpp>

namespace hilbench {

[[nodiscard]] std::string wire_json(const nlohmann::json& value);

}  // namespace hilbench
