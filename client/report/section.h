// A part of the report: a heading, a paragraph and its figures.
#pragma once

#include <string>
#include <vector>

#include "client/report/plot.h"

namespace pumatune::cli::report {

struct Section {
  std::string heading;
  std::string text;
  std::vector<Plot> plots;
};

// A table for index.html: a header row and rows of cells (plain text).
struct Table {
  std::string heading;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

}  // namespace pumatune::cli::report
