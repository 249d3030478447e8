#pragma once
// A journal of a procedure run without the runtime loop (the ergometer's calibration and
// estimation runs): one CSV file per stage under a directory, written row by row while the
// stage runs and flushed every `flush_every_rows` rows, so a stopped or crashed run keeps
// what it recorded. Design/evaluation code: allocates, throws std::runtime_error naming the
// file it cannot write.
#include <fstream>
#include <string>
#include <vector>

namespace fesctl::sessions {

class CsvJournal {
 public:
  CsvJournal(std::string directory, std::string header, int flush_every_rows = 200);
  /// Appends one row to <directory>/<stage>.csv, opening it (with the header) on the first
  /// row of a new stage.
  void row(const std::string& stage, const std::string& line);
  /// The files written so far, in order.
  const std::vector<std::string>& files() const { return files_; }

 private:
  std::string directory_, header_;
  int flush_every_rows_;
  int rows_since_flush_ = 0;
  std::string stage_;
  std::ofstream file_;
  std::vector<std::string> files_;
};

}  // namespace fesctl::sessions
