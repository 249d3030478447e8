#include "fesctl/report/html_report.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

namespace fesctl::report {

std::string html_escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string base64_encode(const std::string& bytes) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) |
                       (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += kAlphabet[v & 63];
  }
  const std::size_t rest = bytes.size() - i;
  if (rest > 0) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (rest == 2) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += rest == 2 ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

HtmlReport::HtmlReport(std::string title) : title_(std::move(title)) {}

void HtmlReport::heading(const std::string& text, int level) {
  if (level < 1 || level > 4) throw std::invalid_argument(fmt::format("heading level {} not in [1, 4]", level));
  body_ += fmt::format("<h{0}>{1}</h{0}>\n", level, html_escape(text));
}

void HtmlReport::paragraph(const std::string& text) { body_ += "<p>" + html_escape(text) + "</p>\n"; }

void HtmlReport::preformatted(const std::string& text) {
  body_ += "<pre>" + html_escape(text) + "</pre>\n";
}

void HtmlReport::warning(const std::string& text) {
  body_ += "<p class=\"warning\">" + html_escape(text) + "</p>\n";
}

void HtmlReport::key_values(const std::vector<std::pair<std::string, std::string>>& rows) {
  body_ += "<table class=\"kv\">\n";
  for (const auto& [k, v] : rows) {
    body_ += "<tr><th>" + html_escape(k) + "</th><td>" + html_escape(v) + "</td></tr>\n";
  }
  body_ += "</table>\n";
}

void HtmlReport::table(const std::vector<std::string>& header,
                       const std::vector<std::vector<std::string>>& rows) {
  body_ += "<table>\n<tr>";
  for (const auto& h : header) body_ += "<th>" + html_escape(h) + "</th>";
  body_ += "</tr>\n";
  for (std::size_t r = 0; r < rows.size(); ++r) {
    if (rows[r].size() != header.size()) {
      throw std::invalid_argument(
          fmt::format("table row {} has {} cells, the header {}", r, rows[r].size(), header.size()));
    }
    body_ += "<tr>";
    for (const auto& c : rows[r]) body_ += "<td>" + html_escape(c) + "</td>";
    body_ += "</tr>\n";
  }
  body_ += "</table>\n";
}

void HtmlReport::figure(const std::string& image_path, const std::string& caption) {
  std::ifstream in(image_path, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("cannot read figure '{}'", image_path));
  std::ostringstream data;
  data << in.rdbuf();
  const bool svg = image_path.size() > 4 && image_path.substr(image_path.size() - 4) == ".svg";
  const std::string mime = svg ? "image/svg+xml" : "image/png";
  body_ += fmt::format("<figure><img alt=\"{0}\" src=\"data:{1};base64,{2}\"/><figcaption>{0}</figcaption></figure>\n",
                       html_escape(caption), mime, base64_encode(data.str()));
}

std::string HtmlReport::html() const {
  return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n<title>" +
         html_escape(title_) +
         "</title>\n<style>\n"
         "body{font-family:Helvetica,Arial,sans-serif;max-width:1000px;margin:2em auto;color:#222}\n"
         "table{border-collapse:collapse;margin:1em 0}th,td{border:1px solid #ccc;padding:3px 8px;"
         "text-align:left}th{background:#f3f3f3}\nfigure{margin:1.5em 0}img{max-width:100%}\n"
         "figcaption{font-size:90%;color:#555}\npre{background:#f7f7f7;padding:.6em;overflow:auto}\n"
         ".warning{background:#fff0f0;border-left:4px solid #c00;padding:.4em .8em}\n"
         "</style>\n</head>\n<body>\n<h1>" +
         html_escape(title_) + "</h1>\n" + body_ + "</body>\n</html>\n";
}

void HtmlReport::write(const std::string& path) const {
  std::ofstream out(path, std::ios::binary);
  out << html();
  out.close();  // a full disk shows when the buffer is written out
  if (!out) throw std::runtime_error(fmt::format("cannot write report '{}'", path));
}

}  // namespace fesctl::report
