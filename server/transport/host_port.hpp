#pragma once
#include <string>

namespace hilbench {

struct HostPort {
  std::string host;
  unsigned short port = 0;
};

// "HOST:PORT" or ":PORT" (loopback); ConfigError naming `option` otherwise.
[[nodiscard]] HostPort parse_host_port(const std::string& text, const std::string& option);
[[nodiscard]] bool is_loopback(const std::string& host);

}  // namespace hilbench
