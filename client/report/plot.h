// A figure as data: its title, axes, legend and series of columns from .dat files in the report's
// directory, written as a gnuplot script that draws it as NAME.svg and NAME.png (client/report/
// gnuplot.h runs it). The .gp and .dat files stay in the directory, so that a user can re-plot.
#pragma once

#include <string>
#include <vector>

#include "absl/status/status.h"

namespace pumatune::cli::report {

struct Series {
  std::string data;                    // a .dat file in the report's directory
  std::string using_;                  // gnuplot's `using`, e.g. "1:20" (columns count from 1)
  std::string title;                   // in the legend
  std::string style = "lines lw 1.5";  // gnuplot's `with`
};

struct Plot {
  std::string name;                    // file stem: NAME.gp, NAME.svg, NAME.png
  std::string title;                   // says which figure of the paper it reproduces
  std::string caption;                 // for index.html: what it shows
  std::string xlabel, ylabel, zlabel;  // with units
  bool log_y = false;
  bool three_d = false;
  bool equal_axes = false;  // x and y at the same scale (2-D plots)
  // More gnuplot commands before the plot, e.g. a shaded interval.
  std::vector<std::string> commands;
  std::vector<Series> series;

  std::string svg() const { return name + ".svg"; }
  std::string png() const { return name + ".png"; }
  std::string script() const { return name + ".gp"; }
};

// The gnuplot script of `plot`: svg, then pngcairo, of the same plot.
std::string GnuplotScript(const Plot& plot);

// Writes `text` to DIR/NAME; INTERNAL naming the file when it cannot be written.
absl::Status WriteTextFile(const std::string& dir, const std::string& name,
                           const std::string& text);

// A .dat table for gnuplot: `comment` lines prefixed by '#', a '#' line of column names, then
// one line per row with every value printed to round-trip precision (%.17g).
std::string DatTable(const std::vector<std::string>& comment,
                     const std::vector<std::string>& columns,
                     const std::vector<std::vector<double>>& rows);

}  // namespace pumatune::cli::report
