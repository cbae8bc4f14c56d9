#pragma once
// The envelope of a control request — JSON object, token, error mapping — shared by every front end
// that changes the running device (the JSON-lines channel, the web dashboard), so that each of them
// goes through the same validation and the same handler, and the counters count them all.
#include <cstdint>
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

namespace hilbench {

class ControlDispatcher {
 public:
  using Handler = std::function<nlohmann::json(const nlohmann::json& request)>;

  ControlDispatcher(std::string token, Handler handler);

  // One request line in, one response out: {"ok":true,...} or {"ok":false,"error":"..."}.
  [[nodiscard]] nlohmann::json respond(const std::string& line);
  // The same for a request already parsed (the dashboard's WebSocket messages).
  [[nodiscard]] nlohmann::json respond(nlohmann::json request);

  [[nodiscard]] bool requires_token() const { return !token_.empty(); }
  [[nodiscard]] bool token_matches(const std::string& token) const { return token_.empty() || token == token_; }
  [[nodiscard]] std::uint64_t requests() const { return requests_; }
  [[nodiscard]] std::uint64_t refused() const { return refused_; }
  [[nodiscard]] std::uint64_t errors() const { return errors_; }
  void count_error() { ++errors_; }  // an envelope error found by a front end (e.g. an overlong line)

 private:
  nlohmann::json dispatch(nlohmann::json request);
  std::string token_;
  Handler handler_;
  std::uint64_t requests_ = 0, refused_ = 0, errors_ = 0;
};

}  // namespace hilbench
