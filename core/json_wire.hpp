#pragma once
// JSON written for a client: a control channel line, a dashboard message, frame or /info. A string that is
// not valid UTF-8 (a client's own bytes quoted in a parse error, a file name that is not UTF-8) is written
// with U+FFFD in place of each bad byte, instead of the exception nlohmann's dump() throws, which would
// escape the I/O loop and end the server (found by tests/fuzz/fuzz_control).
#include <string>

#include <nlohmann/json.hpp>

namespace hilbench {

[[nodiscard]] std::string wire_json(const nlohmann::json& value);

}  // namespace hilbench
