#include "json_wire.hpp"

namespace hilbench {

std::string wire_json(const nlohmann::json& value) { return value.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace); }

}  // namespace hilbench
