#pragma once
// The caregiver web app's files (web/), compiled into seekd by cmake/embed_files.cmake so that
// the binary serves them with nothing installed beside it.

#include <string_view>
#include <vector>

namespace seekd::server {

struct WebAsset {
  std::string_view path;  // "/index.html", "/app.js"
  std::string_view body;
};

const std::vector<WebAsset>& WebAssets();

}  // namespace seekd::server
