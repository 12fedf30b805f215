// The dashboard's files, compiled into the coordinator (assets.cc), so that it serves them with
// nothing to install and nothing fetched from the internet: the page, its script and style from
// server/dashboard/assets/, and Chart.js 3.9.1 from Debian's libjs-chart.js.
#pragma once

#include <optional>
#include <string_view>

namespace pumatune::server {

struct Asset {
  std::string_view content_type;
  std::string_view body;
};

// The file served at `path` ("/" is index.html), or nullopt.
std::optional<Asset> FindAsset(std::string_view path);

}  // namespace pumatune::server
