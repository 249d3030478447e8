// fesctl.run_session: an experiment procedure of the session registry (isotonic cadence
// control, drop-foot ILC; docs/sessions.md), as `fesctl session <name>` runs it.
#include <pybind11/stl.h>

#include <optional>
#include <string>

#include "bindings.hpp"
#include "fesctl/sessions/common/session_definition.hpp"

namespace fesctl::python {

void bind_sessions(py::module_& m) {
  m.def(
      "session_names",
      [] {
        std::vector<std::string> names;
        for (const sessions::SessionDefinition& s : sessions::session_registry()) names.push_back(s.name);
        return names;
      },
      "The sessions run_session() knows (`fesctl session list`).");
  m.def(
      "run_session",
      [](const std::string& name, const std::string& config_path, const std::string& out,
         const std::string& devices, std::optional<std::uint64_t> seed, bool plots) {
        const sessions::SessionDefinition* found = nullptr;
        for (const sessions::SessionDefinition& s : sessions::session_registry())
          if (s.name == name) found = &s;
        if (found == nullptr)
          throw std::invalid_argument("unknown session '" + name + "' (see session_names())");
        sessions::SessionRequest request;
        request.config_path = config_path;
        request.out_dir = out;
        request.devices = devices;
        request.seed = seed;
        request.plots = plots;
        request.command = "session " + name;
        sessions::SessionOutcome outcome;
        {
          py::gil_scoped_release unlocked;
          outcome = found->run(request);
        }
        if (outcome.exit != sessions::SessionExit::ok) {
          // The command line exits non-zero and prints the message; the document is still the result.
          const std::string text = "session " + name + " exit " +
                                   std::to_string(static_cast<int>(outcome.exit)) + ": " + outcome.message;
          if (PyErr_WarnEx(PyExc_RuntimeWarning, text.c_str(), 1) != 0) throw py::error_already_set();
        }
        return to_python(outcome.document);
      },
      py::arg("name"), py::arg("config_path"), py::arg("out"), py::arg("devices") = "sim",
      py::arg("seed") = py::none(), py::arg("plots") = true,
      "Run the session `name` (e.g. 'isotonic-cadence') on config_path, writing into the folder out, as "
      "`fesctl "
      "session <name> config --out out`; returns the session's typed results as the summary.json document (a "
      "dict). A refused design (exit 2) or a stopped trial (exit 3) still returns the document and issues a "
      "RuntimeWarning with the command line's message; bad configuration raises ValueError.");
}

}  // namespace fesctl::python
