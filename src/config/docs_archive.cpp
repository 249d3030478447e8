#include "fesctl/config/docs_archive.hpp"

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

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

namespace {
std::string begin_marker(const std::string& name) { return "<!-- generated: " + name + " -->\n"; }
std::string end_marker(const std::string& name) { return "<!-- end generated: " + name + " -->"; }
}  // namespace

std::optional<std::string> generated_block(const std::string& markdown, const std::string& name) {
  const std::size_t b = markdown.find(begin_marker(name));
  if (b == std::string::npos) return std::nullopt;
  const std::size_t start = b + begin_marker(name).size();
  const std::size_t e = markdown.find(end_marker(name), start);
  if (e == std::string::npos) return std::nullopt;
  FESCTL_ASSERT(start <= e && e <= markdown.size());
  return markdown.substr(start, e - start);
}

std::string with_generated_block(const std::string& markdown, const std::string& name, const std::string& content) {
  const std::size_t b = markdown.find(begin_marker(name));
  const std::size_t start = b + begin_marker(name).size();
  const std::size_t e = b == std::string::npos ? b : markdown.find(end_marker(name), start);
  if (e == std::string::npos) throw std::invalid_argument("no generated block '" + name + "' in the document");
  return markdown.substr(0, start) + content + markdown.substr(e);
}

std::string check_generated_docs(const std::string& path, const std::string& name, const std::string& content) {
  std::ifstream in(path);
  if (!in) return "cannot read " + path;
  std::ostringstream text;
  text << in.rdbuf();
  const std::optional<std::string> block = generated_block(text.str(), name);
  if (!block) return path + " has no block <!-- generated: " + name + " --> ... <!-- end generated: " + name + " -->";
  if (*block == content) return "";
  const char* update = std::getenv("FESCTL_UPDATE_DOCS");
  if (update != nullptr && std::string(update) == "1") {
    std::ofstream(path) << with_generated_block(text.str(), name, content);
    return "";
  }
  return path + ": the generated block '" + name +
         "' is out of date (run the test with FESCTL_UPDATE_DOCS=1 to regenerate it); expected:\n" + content;
}

}  // namespace fesctl::config
