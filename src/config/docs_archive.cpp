#include "config/docs_archive.hpp"

namespace fesctl::config {
namespace {

// A table cell: '|' would end the cell, a newline the row.
std::string cell(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '|') out += "\\|";
    else if (c == '\n') out += ' ';
    else out += c;
  }
  return out;
}

std::string code(const std::string& text) { return text.empty() ? "" : "`" + text + "`"; }

}  // namespace

std::string markdown_table(const std::vector<OptionRow>& rows) {
  std::string out = "| key | type | unit | default | allowed | description |\n|---|---|---|---|---|---|\n";
  for (const OptionRow& r : rows) {
    out += "| " + code(cell(r.key)) + " | " + cell(r.type) + " | " + cell(r.unit) + " | " + cell(r.default_text) +
           " | " + cell(r.allowed) + " | " + cell(r.description) + " |\n";
  }
  return out;
}

}  // namespace fesctl::config
