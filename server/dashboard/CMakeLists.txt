# The coordinator's read-only web dashboard (civetweb, Debian libcivetweb-dev): its routes over
# JobQueries, and its page compiled in, with Chart.js from Debian's libjs-chart.js. No gRPC.
find_package(civetweb CONFIG REQUIRED)
set(PUMATUNE_CHART_JS /usr/share/javascript/chart.js/chart.min.js)
if(NOT EXISTS ${PUMATUNE_CHART_JS})
  message(FATAL_ERROR "${PUMATUNE_CHART_JS} is missing: apt-get install libjs-chart.js")
endif()
set(PUMATUNE_DASHBOARD_ASSETS ${CMAKE_CURRENT_SOURCE_DIR}/assets)
add_library(pumatune_dashboard routes.cc assets.cc dashboard_server.cc)
target_include_directories(pumatune_dashboard PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pumatune_dashboard PUBLIC pumatune_jobs pumatune_store pumatune_proto
                      absl::strings PRIVATE civetweb::civetweb)
set_source_files_properties(assets.cc PROPERTIES
  COMPILE_DEFINITIONS
    "PUMATUNE_DASHBOARD_ASSETS=\"${PUMATUNE_DASHBOARD_ASSETS}\";PUMATUNE_CHART_JS=\"${PUMATUNE_CHART_JS}\""
  OBJECT_DEPENDS
    "${PUMATUNE_DASHBOARD_ASSETS}/index.html;${PUMATUNE_DASHBOARD_ASSETS}/dashboard.js;${PUMATUNE_DASHBOARD_ASSETS}/dashboard.css;${PUMATUNE_CHART_JS}")
