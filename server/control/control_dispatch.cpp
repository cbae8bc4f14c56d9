#include "control_dispatch.hpp"

#include "core/config_error.hpp"
#include "core/json_reader.hpp"

namespace hilbench {

ControlDispatcher::ControlDispatcher(std::string token, Handler handler)
    : authorize_([token](const nlohmann::json&, const std::string* given) -> std::string {
        if (token.empty()) return "";
        if (given == nullptr) return "refused: missing token";
        return *given == token ? "" : "refused: wrong token";
      }),
      requires_token_(!token.empty()),
      handler_(std::move(handler)) {}

ControlDispatcher::ControlDispatcher(Authorizer authorize, bool requires_token, Handler handler)
    : authorize_(std::move(authorize)), requires_token_(requires_token), handler_(std::move(handler)) {}

nlohmann::json ControlDispatcher::respond(const std::string& line) {
  ++requests_;
  nlohmann::json request;
  try {
    request = parse_json_text(line);
  } catch (const ConfigError& e) {
    ++errors_;
    return {{"ok", false}, {"error", e.what()}};
  }
  return dispatch(std::move(request));
}

nlohmann::json ControlDispatcher::respond(nlohmann::json request) {
  ++requests_;
  return dispatch(std::move(request));
}

nlohmann::json ControlDispatcher::dispatch(nlohmann::json request) {
  if (!request.is_object()) {
    ++errors_;
    return {{"ok", false}, {"error", "expected a JSON object per line, got " + request.dump()}};
  }
  {
    const auto it = request.find("token");
    // A token that is not a string can match none (its JSON text is compared).
    const std::string given = it == request.end() ? std::string() : it->is_string() ? it->get<std::string>() : it->dump();
    const std::string why = authorize_(request, it != request.end() ? &given : nullptr);
    if (!why.empty()) {
      ++refused_;
      return {{"ok", false}, {"error", why}};
    }
  }
  request.erase("token");  // harmless when no token is configured
  try {
    nlohmann::json response = handler_(request);
    response["ok"] = true;
    return response;
  } catch (const ConfigError& e) {
    ++errors_;
    return {{"ok", false}, {"error", e.what()}};
  } catch (const std::exception& e) {
    ++errors_;
    return {{"ok", false}, {"error", std::string("internal error: ") + e.what()}};
  }
}

}  // namespace hilbench
