// A plain-text table with aligned columns, for the human-readable output of the commands.
#pragma once

#include <string>
#include <vector>

namespace pumatune::cli {

class TextTable {
 public:
  explicit TextTable(std::vector<std::string> header) : header_(std::move(header)) {}

  void AddRow(std::vector<std::string> cells) { rows_.push_back(std::move(cells)); }

  // One line per row, header first: the first column left-aligned, the others right-aligned,
  // two spaces apart. Widths count UTF-8 characters, so units such as "N·m" align.
  std::string Format() const;

 private:
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
};

// A number for a table: 6 significant digits, and 0 for −0.
std::string FormatNumber(double x);

}  // namespace pumatune::cli
