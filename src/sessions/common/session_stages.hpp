#pragma once
// What a session ran and what it did not, in the order of its script. Every stage a
// session plans is recorded exactly once: completed, stopped (by the safety supervisor or
// the operator), refused (a model or design that failed its acceptance) or not run (and
// why). The summary's "stages" list and "all_tests_completed" come from here, so a
// refused or stopped run can never look like a complete one.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace fesctl::sessions {

enum class StageStatus { completed, stopped, refused, not_run };
const char* to_string(StageStatus s);

struct StageRecord {
  std::string stage;     ///< e.g. "prbs", "identification", "design", "ct"
  bool is_test = false;  ///< a trial on the rig (counts for all_tests_completed)
  StageStatus status = StageStatus::not_run;
  std::string detail;  ///< why stopped, refused or not run ("" when completed)
};

class SessionStages {
 public:
  /// Records a stage; a stage recorded twice keeps the later record (e.g. planned as
  /// not_run first, then run).
  void record(const std::string& stage, bool is_test, StageStatus status, const std::string& detail = "");
  void completed(const std::string& stage, bool is_test) { record(stage, is_test, StageStatus::completed); }
  void not_run(const std::string& stage, bool is_test, const std::string& why) {
    record(stage, is_test, StageStatus::not_run, why);
  }
  const std::vector<StageRecord>& stages() const { return stages_; }
  /// True exactly when at least one test was planned and every planned test completed.
  bool all_tests_completed() const;
  /// The first stage that was refused ("" if none) and why.
  const StageRecord* first_refused() const;
  /// [{"stage", "status", "detail"?}, ...]
  nlohmann::json to_json() const;

 private:
  std::vector<StageRecord> stages_;
};

}  // namespace fesctl::sessions
