// SPDX-License-Identifier: Apache-2.0
#include "app/replay_report.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

#include "app/latency_plot.hpp"
#include "app/overlay_renderer.hpp"
#include "base/file_io.hpp"
#include "codecs/image_file.hpp"

namespace panonav::app {
namespace {

std::string fixed(double v, int digits) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string cell(const std::string& escaped, const char* cls = nullptr) {
  return cls == nullptr ? "<td>" + escaped + "</td>"
                        : std::string("<td class=\"") + cls + "\">" + escaped + "</td>";
}

constexpr const char* kStyle =
    "body{font-family:'DejaVu Sans',sans-serif;margin:1.5em;color:#1f1f24}"
    "table{border-collapse:collapse}td,th{padding:.3em .7em;border-bottom:1px solid #ddd;"
    "text-align:left;vertical-align:top}td.n{text-align:right;font-variant-numeric:tabular-nums}"
    ".skip{color:#b3261e}img.overlay{width:640px;max-width:100%;border:1px solid #ccc}"
    "p.summary{font-weight:bold}";

std::string row_html(const ReplayRow& r) {
  std::string h = "<tr id=\"frame-" + std::to_string(r.index) + "\">";
  h += cell(std::to_string(r.index), "n");
  h += cell(html_escape(r.name));
  if (!r.skipped.empty()) {
    h += "<td colspan=\"5\" class=\"skip\">skipped: " + html_escape(r.skipped) + "</td></tr>\n";
    return h;
  }
  h += cell(r.latency_ms >= 0.0 ? fixed(r.latency_ms, 1) + " ms" : "", "n");
  if (r.sectors == 0) {
    h += cell("");
  } else if (r.nearest) {
    h += cell(fixed(r.nearest->range_m, 2) + " m at " + fixed(r.nearest->bearing_deg, 1) + "&deg;");
  } else {
    h += cell("none");
  }
  h += cell(r.sectors == 0
                ? ""
                : std::to_string(r.counts.free) + " / " + std::to_string(r.counts.obstacle) +
                      " / " + std::to_string(r.counts.unknown),
            "n");
  h += cell(r.error_median_m
                ? fixed(*r.error_median_m, 3) + " m / " + fixed(*r.error_mean_m, 3) + " m"
                : "no truth",
            "n");
  if (r.overlay.empty()) {
    h += cell("");
  } else {
    const std::string src = html_escape(url_path_escape(r.overlay));
    h += "<td><a href=\"" + src + "\"><img class=\"overlay\" loading=\"lazy\" src=\"" + src +
         "\" alt=\"overlay of " + html_escape(r.name) + "\"></a></td>";
  }
  return h + "</tr>\n";
}

}  // namespace

std::string html_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string url_path_escape(std::string_view name) {
  static constexpr char kHex[] = "0123456789ABCDEF";
  std::string out;
  for (const char ch : name) {
    const auto c = static_cast<unsigned char>(ch);
    const bool plain = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
                       c == '-' || c == '.' || c == '_' || c == '~' || c == '/';
    if (plain) {
      out += ch;
    } else {
      out += '%';
      out += kHex[c >> 4];
      out += kHex[c & 15];
    }
  }
  return out;
}

std::string replay_index_html(const ReplayPage& page) {
  std::string h =
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      "<title>panonav replay</title>\n<style>";
  h += kStyle;
  h += "</style>\n</head>\n<body>\n<h1>panonav replay</h1>\n";
  h += "<p>" + html_escape(page.heading) + "</p>\n";
  h += "<p class=\"summary\">" + html_escape(page.summary) + "</p>\n";
  for (const std::string& n : page.notes) h += "<p>" + html_escape(n) + "</p>\n";
  if (!page.latency_plot.empty()) {
    h += "<p><img src=\"" + html_escape(url_path_escape(page.latency_plot)) +
         "\" alt=\"latency per frame with the run's p50 and p99\"></p>\n";
  }
  h += "<table>\n<thead><tr><th>#</th><th>frame</th><th>latency</th><th>nearest obstacle</th>"
       "<th>free / obstacle / unknown</th><th>sector error median / mean</th><th>overlay</th>"
       "</tr></thead>\n<tbody>\n";
  for (const ReplayRow& r : page.rows) h += row_html(r);
  h += "</tbody>\n</table>\n</body>\n</html>\n";
  return h;
}

Status write_replay_report(const std::string& out_dir, ReplayPage page, double p50_ms,
                           double p99_ms, std::span<const std::string> inputs) {
  if (overlay_available()) {
    std::vector<double> ms;
    for (const ReplayRow& r : page.rows) ms.push_back(r.latency_ms);
    RgbImage plot;
    PANONAV_RETURN_IF_ERROR(draw_latency_plot(ms, p50_ms, p99_ms, plot));
    PANONAV_RETURN_IF_ERROR(codecs::write_png_rgb(out_dir + "/latency.png", plot.view(), inputs));
    page.latency_plot = "latency.png";
  } else {
    page.notes.push_back("No overlays or latency plot: this panonav was built without cairo.");
  }
  const std::string html = replay_index_html(page);
  return write_output_file(out_dir + "/index.html",
                           {reinterpret_cast<const std::uint8_t*>(html.data()), html.size()},
                           inputs);
}

}  // namespace panonav::app
