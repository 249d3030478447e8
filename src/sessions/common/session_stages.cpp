#include "fesctl/sessions/common/session_stages.hpp"

#include <algorithm>

namespace fesctl::sessions {

const char* to_string(StageStatus s) {
  switch (s) {
    case StageStatus::completed:
      return "completed";
    case StageStatus::stopped:
      return "stopped";
    case StageStatus::refused:
      return "refused";
    case StageStatus::not_run:
      return "not_run";
  }
  return "not_run";
}

void SessionStages::record(const std::string& stage, bool is_test, StageStatus status,
                           const std::string& detail) {
  StageRecord r{stage, is_test, status, detail};
  const auto it =
      std::find_if(stages_.begin(), stages_.end(), [&](const StageRecord& s) { return s.stage == stage; });
  if (it != stages_.end()) {
    *it = std::move(r);
  } else {
    stages_.push_back(std::move(r));
  }
}

bool SessionStages::all_tests_completed() const {
  bool any = false;
  for (const StageRecord& s : stages_) {
    if (!s.is_test) continue;
    any = true;
    if (s.status != StageStatus::completed) return false;
  }
  return any;
}

const StageRecord* SessionStages::first_refused() const {
  for (const StageRecord& s : stages_) {
    if (s.status == StageStatus::refused) return &s;
  }
  return nullptr;
}

nlohmann::json SessionStages::to_json() const {
  nlohmann::json list = nlohmann::json::array();
  for (const StageRecord& s : stages_) {
    nlohmann::json j{{"stage", s.stage}, {"status", to_string(s.status)}, {"test", s.is_test}};
    if (!s.detail.empty()) j["detail"] = s.detail;
    list.push_back(std::move(j));
  }
  return list;
}

}  // namespace fesctl::sessions
