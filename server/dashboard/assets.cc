#include "server/dashboard/assets.h"

#include <cstddef>

// Each file's bytes between two symbols, by the assembler's .incbin (the paths come from
// server/dashboard/CMakeLists.txt).
#define PUMATUNE_ASSET(name, path)                                               \
  extern "C" const char name##_begin[], name##_end[];                            \
  asm(".section .rodata\n.global " #name "_begin\n.global " #name "_end\n" #name \
      "_begin:\n.incbin \"" path "\"\n" #name "_end:\n.byte 0\n.previous\n")

PUMATUNE_ASSET(pumatune_index_html, PUMATUNE_DASHBOARD_ASSETS "/index.html");
PUMATUNE_ASSET(pumatune_dashboard_js, PUMATUNE_DASHBOARD_ASSETS "/dashboard.js");
PUMATUNE_ASSET(pumatune_dashboard_css, PUMATUNE_DASHBOARD_ASSETS "/dashboard.css");
PUMATUNE_ASSET(pumatune_chart_js, PUMATUNE_CHART_JS);

namespace pumatune::server {
namespace {

std::string_view Between(const char* begin, const char* end) {
  return {begin, static_cast<size_t>(end - begin)};
}

}  // namespace

std::optional<Asset> FindAsset(std::string_view path) {
  if (path == "/" || path == "/index.html") {
    return Asset{"text/html; charset=utf-8",
                 Between(pumatune_index_html_begin, pumatune_index_html_end)};
  }
  if (path == "/dashboard.js") {
    return Asset{"text/javascript; charset=utf-8",
                 Between(pumatune_dashboard_js_begin, pumatune_dashboard_js_end)};
  }
  if (path == "/dashboard.css") {
    return Asset{"text/css; charset=utf-8",
                 Between(pumatune_dashboard_css_begin, pumatune_dashboard_css_end)};
  }
  if (path == "/chart.min.js") {
    return Asset{"text/javascript; charset=utf-8",
                 Between(pumatune_chart_js_begin, pumatune_chart_js_end)};
  }
  return std::nullopt;
}

}  // namespace pumatune::server
