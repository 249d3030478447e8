#pragma once
// An output folder holds one run. `fesctl session <name> ... --out DIR` refuses a DIR that
// is not empty, unless `--replace` is given; then DIR must hold a previous fesctl run (a
// session.log or summary.json at its top), whose contents are removed before the new run
// starts. So a refused or stopped run never sits beside an older run's summary.json and
// report.html, and --replace cannot wipe a folder that is not a run (e.g. --out ~).
// Refusing rather than staging in a temporary folder keeps the crash-safe journals of a
// running session where they will stay (DIR/logs), so a crash leaves them in DIR.
#include <string>

namespace fesctl::sessions {

/// Creates `out_dir` (and its parents) or empties it as described above. Throws
/// std::invalid_argument naming --out and the folder when it refuses, std::runtime_error
/// naming the path when the file system fails.
void prepare_output_folder(const std::string& out_dir, bool replace);

}  // namespace fesctl::sessions
