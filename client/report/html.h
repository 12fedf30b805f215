// index.html of a report: the job's facts, every figure (PNG, with links to its SVG, gnuplot
// script and data), the tables, and the job's spec.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "client/report/section.h"

namespace pumatune::cli::report {

struct Page {
  std::string title;
  std::vector<std::pair<std::string, std::string>> facts;  // e.g. {"seed", "1"}
  std::vector<Section> sections;
  std::vector<Table> tables;
  std::string spec_json;  // the job's spec, protobuf JSON
};

// A self-contained HTML5 page: no scripts, no external resources; images by relative name.
std::string Html(const Page& page);

// `text` with &, <, >, " escaped.
std::string EscapeHtml(const std::string& text);

}  // namespace pumatune::cli::report
