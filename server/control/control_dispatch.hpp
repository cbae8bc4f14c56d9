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
  // Whether a request's token (nullptr: none given) opens it: "" yes, else why not ("refused: ...").
  // A lab's: the teacher's token opens every seat, a seat's token only that seat.
  using Authorizer = std::function<std::string(const nlohmann::json& request, const std::string* token)>;

  // One token for everything ("" = none needed).
  ControlDispatcher(std::string token, Handler handler);
  // `requires_token`: whether any request needs one (a non-loopback bind is refused otherwise).
  ControlDispatcher(Authorizer authorize, bool requires_token, Handler handler);

  // One request line in, one response out: {"ok":true,...} or {"ok":false,"error":"..."}.
  [[nodiscard]] nlohmann::json respond(const std::string& line);
  // The same for a request already parsed (the dashboard's WebSocket messages).
  [[nodiscard]] nlohmann::json respond(nlohmann::json request);

  [[nodiscard]] bool requires_token() const { return requires_token_; }
  [[nodiscard]] std::uint64_t requests() const { return requests_; }
  [[nodiscard]] std::uint64_t refused() const { return refused_; }
  [[nodiscard]] std::uint64_t errors() const { return errors_; }
  void count_error() { ++errors_; }  // an envelope error found by a front end (e.g. an overlong line)

 private:
  nlohmann::json dispatch(nlohmann::json request);
  Authorizer authorize_;
  bool requires_token_ = false;
  Handler handler_;
  std::uint64_t requests_ = 0, refused_ = 0, errors_ = 0;
};

}  // namespace hilbench
