#include "fesctl/sessions/common/csv_journal.hpp"

#include <filesystem>
#include <stdexcept>
#include <utility>

namespace fesctl::sessions {

CsvJournal::CsvJournal(std::string directory, std::string header, int flush_every_rows)
    : directory_(std::move(directory)), header_(std::move(header)), flush_every_rows_(flush_every_rows) {
  std::error_code ec;
  std::filesystem::create_directories(directory_, ec);
  if (ec) throw std::runtime_error("cannot create journal directory " + directory_ + ": " + ec.message());
}

void CsvJournal::row(const std::string& stage, const std::string& line) {
  if (stage != stage_ || !file_.is_open()) {
    if (file_.is_open()) file_.close();
    stage_ = stage;
    const std::string path = directory_ + "/" + stage + ".csv";
    file_.open(path);
    if (!file_) throw std::runtime_error("cannot write " + path);
    file_ << header_ << '\n';
    file_.flush();
    files_.push_back(path);
    rows_since_flush_ = 0;
  }
  file_ << line << '\n';
  if (++rows_since_flush_ >= flush_every_rows_) {
    file_.flush();
    rows_since_flush_ = 0;
  }
  if (!file_) throw std::runtime_error("cannot write " + directory_ + "/" + stage + ".csv");
}

}  // namespace fesctl::sessions
