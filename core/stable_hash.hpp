#pragma once
// FNV-1a, 64-bit: the same on every machine and standard library (std::hash is not), so a value computed
// on one runner (a shard assignment, the plant hash in a packet record's header) matches on another.
#include <cstdint>
#include <string_view>

namespace hilbench {

[[nodiscard]] constexpr std::uint64_t stable_hash(std::string_view text) {
  std::uint64_t h = 14695981039346656037ULL;
  for (const char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ULL;
  }
  return h;
}

}  // namespace hilbench
