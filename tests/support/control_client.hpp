#pragma once
// A test client for the serve control channel: one JSON request line out, one response line in.
#include <string>

#include <nlohmann/json.hpp>

namespace hilbench::test {

class ControlClient {
 public:
  explicit ControlClient(int port);
  ~ControlClient();
  ControlClient(const ControlClient&) = delete;
  ControlClient& operator=(const ControlClient&) = delete;
  nlohmann::json request(const std::string& line);
  nlohmann::json request_json(const nlohmann::json& j) { return request(j.dump()); }

 private:
  int fd_ = -1;
  std::string pending_;
};

// The control port from a ready line ("... control 127.0.0.1:PORT").
int control_port(const std::string& ready_line);

}  // namespace hilbench::test
