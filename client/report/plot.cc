#include "client/report/plot.h"

#include <fstream>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_replace.h"

namespace pumatune::cli::report {
namespace {

constexpr char kSize[] = "size 960,540";

// A double-quoted gnuplot string.
std::string Quote(const std::string& text) {
  return absl::StrCat("\"", absl::StrReplaceAll(text, {{"\\", "\\\\"}, {"\"", "\\\""}}), "\"");
}

std::string PlotCommand(const Plot& plot) {
  std::vector<std::string> parts;
  for (const Series& s : plot.series) {
    parts.push_back(absl::StrCat(Quote(s.data), " using ", s.using_, " with ", s.style, " title ",
                                 Quote(s.title)));
  }
  return absl::StrCat(plot.three_d ? "splot " : "plot ", absl::StrJoin(parts, ", \\\n     "), "\n");
}

}  // namespace

std::string GnuplotScript(const Plot& plot) {
  std::string out = absl::StrCat("# ", plot.title, "\n# ", plot.caption,
                                 "\n# Re-plot with: gnuplot ", plot.script(), "\n");
  absl::StrAppend(&out, "set encoding utf8\n");
  absl::StrAppend(&out, "set title ", Quote(plot.title), "\n");
  absl::StrAppend(&out, "set xlabel ", Quote(plot.xlabel), "\n");
  absl::StrAppend(&out, "set ylabel ", Quote(plot.ylabel), "\n");
  if (!plot.zlabel.empty()) absl::StrAppend(&out, "set zlabel ", Quote(plot.zlabel), " rotate\n");
  absl::StrAppend(&out, "set grid\nset key box opaque\n");
  if (plot.log_y) absl::StrAppend(&out, "set logscale y\n");
  if (plot.equal_axes) absl::StrAppend(&out, "set size ratio -1\n");
  if (plot.three_d) absl::StrAppend(&out, "set view 60,30\nset xyplane 0\n");
  for (const std::string& command : plot.commands) absl::StrAppend(&out, command, "\n");
  absl::StrAppend(&out, "set terminal svg ", kSize, " dynamic noenhanced font 'Sans,12'\n");
  absl::StrAppend(&out, "set output ", Quote(plot.svg()), "\n", PlotCommand(plot));
  absl::StrAppend(&out, "set terminal pngcairo ", kSize, " noenhanced font 'Sans,10'\n");
  absl::StrAppend(&out, "set output ", Quote(plot.png()), "\nreplot\nunset output\n");
  return out;
}

absl::Status WriteTextFile(const std::string& dir, const std::string& name,
                           const std::string& text) {
  const std::string path = absl::StrCat(dir, "/", name);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  if (!out) return absl::InternalError(absl::StrCat("cannot write '", path, "'"));
  return absl::OkStatus();
}

std::string DatTable(const std::vector<std::string>& comment,
                     const std::vector<std::string>& columns,
                     const std::vector<std::vector<double>>& rows) {
  std::string out;
  for (const std::string& line : comment) absl::StrAppend(&out, "# ", line, "\n");
  absl::StrAppend(&out, "# ", absl::StrJoin(columns, " "), "\n");
  for (const std::vector<double>& row : rows) {
    for (size_t c = 0; c < row.size(); ++c) {
      absl::StrAppend(&out, c == 0 ? "" : " ", absl::StrFormat("%.17g", row[c]));
    }
    absl::StrAppend(&out, "\n");
  }
  return out;
}

}  // namespace pumatune::cli::report
