#pragma once
// The dashboard's front end (server/http/web/*), embedded into the binary at build time by
// embed_assets.cmake, so that the page served always matches the server that serves it.
#include <span>
#include <string_view>

namespace hilbench {

struct WebAsset {
  std::string_view path;          // URL path, e.g. "/app.js" ("/" is index.html)
  std::string_view content_type;  // e.g. "text/javascript; charset=utf-8"
  std::string_view body;
};

[[nodiscard]] std::span<const WebAsset> web_assets();
[[nodiscard]] const WebAsset* find_web_asset(std::string_view path);

}  // namespace hilbench
