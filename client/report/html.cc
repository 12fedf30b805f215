#include "client/report/html.h"

#include <algorithm>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_replace.h"

namespace pumatune::cli::report {
namespace {

constexpr char kStyle[] =
    "body{font-family:sans-serif;max-width:1000px;margin:2em auto;padding:0 1em;color:#222}"
    "figure{margin:1.5em 0}figure img{width:100%;border:1px solid #ccc}"
    "figcaption{font-size:90%;color:#444}table{border-collapse:collapse;margin:1em 0}"
    "td,th{border:1px solid #ccc;padding:2px 6px;font-size:85%}td{text-align:right}"
    "td:first-child{text-align:left}pre{background:#f4f4f4;padding:1em;overflow:auto}"
    "dt{font-weight:bold;float:left;clear:left;width:11em}dd{margin-left:12em}";

std::string Figure(const Plot& plot) {
  std::string links = absl::StrCat("<a href=\"", EscapeHtml(plot.svg()), "\">SVG</a> · <a href=\"",
                                   EscapeHtml(plot.script()), "\">gnuplot script</a>");
  std::vector<std::string> seen;
  for (const Series& s : plot.series) {
    if (std::find(seen.begin(), seen.end(), s.data) != seen.end()) continue;
    seen.push_back(s.data);
    absl::StrAppend(&links, " · <a href=\"", EscapeHtml(s.data), "\">", EscapeHtml(s.data), "</a>");
  }
  return absl::StrCat("<figure id=\"", EscapeHtml(plot.name), "\"><img src=\"",
                      EscapeHtml(plot.png()), "\" alt=\"", EscapeHtml(plot.title),
                      "\"><figcaption><b>", EscapeHtml(plot.title), ".</b> ",
                      EscapeHtml(plot.caption), "<br>", links, "</figcaption></figure>\n");
}

std::string TableHtml(const Table& table) {
  std::string out = absl::StrCat("<h3>", EscapeHtml(table.heading), "</h3>\n<table><tr>");
  for (const std::string& cell : table.header) {
    absl::StrAppend(&out, "<th>", EscapeHtml(cell), "</th>");
  }
  absl::StrAppend(&out, "</tr>\n");
  for (const std::vector<std::string>& row : table.rows) {
    absl::StrAppend(&out, "<tr>");
    for (const std::string& cell : row) absl::StrAppend(&out, "<td>", EscapeHtml(cell), "</td>");
    absl::StrAppend(&out, "</tr>\n");
  }
  return out + "</table>\n";
}

}  // namespace

std::string EscapeHtml(const std::string& text) {
  return absl::StrReplaceAll(text,
                             {{"&", "&amp;"}, {"<", "&lt;"}, {">", "&gt;"}, {"\"", "&quot;"}});
}

std::string Html(const Page& page) {
  std::string out =
      absl::StrCat("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>",
                   EscapeHtml(page.title), "</title><style>", kStyle, "</style></head><body>\n<h1>",
                   EscapeHtml(page.title), "</h1>\n<dl>\n");
  for (const auto& [name, value] : page.facts) {
    absl::StrAppend(&out, "<dt>", EscapeHtml(name), "</dt><dd>", EscapeHtml(value), "</dd>\n");
  }
  absl::StrAppend(&out, "</dl>\n");
  for (const Section& section : page.sections) {
    absl::StrAppend(&out, "<h2>", EscapeHtml(section.heading), "</h2>\n<p>",
                    EscapeHtml(section.text), "</p>\n");
    for (const Plot& plot : section.plots) absl::StrAppend(&out, Figure(plot));
  }
  if (!page.tables.empty()) absl::StrAppend(&out, "<h2>Tables</h2>\n");
  for (const Table& table : page.tables) absl::StrAppend(&out, TableHtml(table));
  if (!page.spec_json.empty()) {
    absl::StrAppend(&out, "<h2>The job's spec</h2>\n<pre>", EscapeHtml(page.spec_json), "</pre>\n");
  }
  absl::StrAppend(&out, "</body></html>\n");
  return out;
}

}  // namespace pumatune::cli::report
