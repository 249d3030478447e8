#pragma once
// A self-contained HTML report: headings, paragraphs, key/value and column tables, and
// figures embedded as data: URIs (base64 SVG or PNG) so the single file can be mailed or
// archived; the figure files themselves are kept beside it. Text is HTML-escaped.
#include <string>
#include <vector>

namespace fesctl::report {

std::string html_escape(const std::string& text);
std::string base64_encode(const std::string& bytes);

class HtmlReport {
 public:
  explicit HtmlReport(std::string title);

  void heading(const std::string& text, int level = 2);
  void paragraph(const std::string& text);
  /// Preformatted text (logs, polynomials).
  void preformatted(const std::string& text);
  /// A two-column table of names and values.
  void key_values(const std::vector<std::pair<std::string, std::string>>& rows);
  /// A table with a header row; every row must have header.size() cells (throws
  /// std::invalid_argument naming the row otherwise).
  void table(const std::vector<std::string>& header,
             const std::vector<std::vector<std::string>>& rows);
  /// Embeds an image file (".svg" or ".png", read now) with a caption; throws
  /// std::runtime_error naming the file when it cannot be read.
  void figure(const std::string& image_path, const std::string& caption);
  /// A highlighted warning (e.g. a stop of stimulation, a failed margin).
  void warning(const std::string& text);

  std::string html() const;
  /// Writes html() to path; throws std::runtime_error naming the path on failure.
  void write(const std::string& path) const;

 private:
  std::string title_;
  std::string body_;
};

}  // namespace fesctl::report
