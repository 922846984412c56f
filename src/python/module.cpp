// _quadmc: the pybind11 extension behind the `quadmc` Python package
// (src/python/quadmc/__init__.py; docs/design.md, "Python module"). It drives the same
// library objects as the CLI: SimulationCase for simulate, StudySession for run,
// read_study_table for Study.samples(); nothing of the engine is re-implemented.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <exception>
#include <optional>
#include <thread>

#include "controllers.hpp"
#include "io/damage_probe.hpp"
#include "io/h5.hpp"
#include "quadmc/build_info.hpp"
#include "quadmc/sim/plant_info.hpp"
#include "quadmc/sim/status.hpp"
#include "quadmc/sim/variant.hpp"
#include "quadmc/study/config.hpp"
#include "quadmc/study/distribution.hpp"
#include "quadmc/study/parameters.hpp"
#include "quadmc/study/sampler.hpp"
#include "quadmc/study/statistics.hpp"
#include "quadmc/study/study_summary.hpp"
#include "quadmc/workflow/errors.hpp"
#include "quadmc/workflow/output_file.hpp"
#include "quadmc/workflow/rare_session.hpp"
#include "quadmc/workflow/worst_session.hpp"
#include "quadmc/workflow/simulation_case.hpp"
#include "quadmc/workflow/study_session.hpp"
#include "quadmc/workflow/study_table.hpp"

namespace py = pybind11;

namespace quadmc {
namespace {

// A contiguous numpy array of `rows` x `width` doubles (1-D when width is 1).
py::array_t<double> to_array(const std::vector<double>& v, std::size_t width) {
  const std::size_t rows = width ? v.size() / width : 0;
  py::array_t<double> a = width == 1
                              ? py::array_t<double>({static_cast<py::ssize_t>(rows)})
                              : py::array_t<double>({static_cast<py::ssize_t>(rows),
                                                     static_cast<py::ssize_t>(width)});
  if (!v.empty()) std::memcpy(a.mutable_data(), v.data(), v.size() * sizeof(double));
  return a;
}

py::dict simulate(const std::string& config, const std::string& variant,
                  const std::vector<std::string>& sets, std::optional<long> sample,
                  std::optional<long> point, const std::string& out,
                  const std::string& command_line) {
  SimulationRequest rq;
  rq.config = config;
  rq.variant = variant;
  rq.sets = sets;
  rq.sample = sample;
  rq.point = point;
  rq.command_line = command_line;
  std::optional<SimulationCase> c;
  {
    py::gil_scoped_release release;
    c.emplace(rq);
    if (!out.empty()) c->claim_output(out, false);
    c->run();
    if (!out.empty()) c->write(out);
  }
  const SimulationResult& r = c->result();
  py::dict trace, units, metrics;
  for (const auto& col : c->trace().columns()) {
    trace[py::str(col.name)] = to_array(col.data, static_cast<std::size_t>(col.width));
    units[py::str(col.name)] = col.unit;
  }
  for (const auto& mc : metric_columns(c->config().scenario.plant))
    metrics[py::str(mc.name)] = r.metrics[static_cast<std::size_t>(mc.slot)];
  py::dict d;
  d["variant"] = c->variant().name;
  d["plant"] = plant_name(c->config().scenario.plant);
  d["status"] = std::string(status_name(r.status));
  d["message"] = r.message;
  d["metrics"] = metrics;
  d["trace"] = trace;
  d["units"] = units;
  d["steps"] = r.steps;
  d["simulated_s"] = r.simulated_s;
  d["fail_time_s"] = r.fail_time_s;
  d["final_error"] = c->final_error();
  d["wall_time_s"] = c->wall_time_s();
  d["config"] = c->config().resolved_ini();
  return d;
}

// Runs a study on a worker thread while this (the Python) thread polls for signals every
// 50 ms: a KeyboardInterrupt sets the session's stop flag, the simulations in flight
// finish, their rows are written and the file stays resumable; then it is re-raised.
py::dict run(const std::string& config, const std::vector<std::string>& sets,
             std::optional<long> samples, std::optional<std::string> seed, int threads,
             const std::string& out, const std::string& mode,
             const std::vector<std::string>& requirements, const py::object& progress,
             const py::object& warn, const std::string& command_line) {
  StudyRequest rq;
  rq.config = config;
  rq.sets = sets;
  rq.samples = samples;
  rq.seed = seed;
  rq.threads = threads;
  rq.out = out;
  rq.requirements = requirements;
  rq.command_line = command_line;
  if (mode == "create") {
    rq.mode = StudyRequest::Mode::kCreate;
  } else if (mode == "resume") {
    rq.mode = StudyRequest::Mode::kResume;
  } else if (mode == "force") {
    rq.mode = StudyRequest::Mode::kForce;
  } else {
    throw ConfigError("mode '" + mode + "' must be create, resume or force");
  }
  // A warning never replaces the exception being raised (warnings as errors): its own
  // failure is reported as unraisable.
  auto safe_warn = [&](const std::string& text) {
    try {
      warn(text);
    } catch (py::error_already_set& e) {
      e.discard_as_unraisable("quadmc.run warning");
    }
  };
  // Set-up, the run and the summaries need no Python: the GIL is released for all.
  std::optional<StudySession> session;
  {
    py::gil_scoped_release release;
    session.emplace(rq);
  }
  for (const auto& w : session->warnings()) warn(w);
  {
    py::gil_scoped_release release;
    session->open();
  }
  std::atomic<std::uint64_t> done{0}, total{0};
  session->set_progress([&](std::uint64_t d, std::uint64_t t) {
    done = d;
    total = t;
  });
  std::atomic<bool> finished{false};
  std::exception_ptr error, poll_error;
  std::optional<py::error_already_set> pending;  // KeyboardInterrupt or the callback's
  std::uint64_t shown = ~std::uint64_t{0};
  // Calls the progress callback when there is news; its exception stops the run.
  auto report_progress = [&] {
    if (pending || progress.is_none() || total.load() == 0 || done.load() == shown)
      return;
    shown = done.load();
    try {
      progress(shown, total.load());
    } catch (py::error_already_set& e) {
      pending.emplace(std::move(e));
      session->stop_flag() = true;
    }
  };
  {
    py::gil_scoped_release release;
    std::thread worker([&] {
      try {
        session->run();
      } catch (...) {
        error = std::current_exception();
      }
      finished = true;
    });
    try {
      while (!finished.load()) {
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
        py::gil_scoped_acquire acquire;
        if (!pending && PyErr_CheckSignals() != 0) {
          pending.emplace();
          session->stop_flag() = true;
        }
        report_progress();
      }
    } catch (...) {  // never unwind past a running worker
      poll_error = std::current_exception();
      session->stop_flag() = true;
    }
    worker.join();
  }
  report_progress();  // the last block's count
  StudyReport report;
  try {
    py::gil_scoped_release release;
    report = session->finish();
  } catch (...) {
    if (pending)
      safe_warn("interrupted, and the results so far could not be stored (below); '" +
                session->output() + ".partial' may be incomplete");
    throw;
  }
  if (report.invalid > 0) safe_warn(report.invalid_warning());
  if (error && (pending || poll_error)) {  // the run failed too: say so, raise the first
    try {
      std::rethrow_exception(error);
    } catch (...) {
      safe_warn("the run also failed: " + h5::current_exception_message());
    }
  }
  if (pending) {
    safe_warn(
        report.complete
            ? "interrupted after the last simulation: '" + report.out + "' is complete"
            : "interrupted; " + std::to_string(report.not_run) +
                  " simulations not run yet. Results so far are in '" + report.partial +
                  "'; finish with quadmc.run(..., resume=True) or quadmc run "
                  "STUDY.ini --resume --out " +
                  report.out);
    pending->restore();
    throw py::error_already_set();
  }
  if (poll_error) std::rethrow_exception(poll_error);
  if (error) std::rethrow_exception(error);
  py::list criteria;
  for (const auto& c : report.criteria) {
    py::dict d;
    d["variant"] = c.variant;
    d["criterion"] = c.text;
    d["point"] = c.point;
    d["value"] = c.value;
    d["ci_lo"] = c.ci_lo;
    d["ci_hi"] = c.ci_hi;
    d["n"] = c.n;
    d["passed"] = c.pass;
    criteria.append(d);
  }
  py::dict d;
  d["out"] = report.out;
  d["partial"] = report.partial;
  d["complete"] = report.complete;
  d["not_run"] = report.not_run;
  d["errors"] = report.errors;
  d["threads"] = report.threads;
  d["brief"] = report.brief();
  d["criteria"] = criteria;
  return d;
}

py::dict read_table(const std::string& path) {
  StudyTable t;
  {
    py::gil_scoped_release release;
    t = read_study_table(path);
  }
  py::list columns;
  for (const auto& c : t.columns) {
    py::dict d;
    d["name"] = c.name;
    d["unit"] = c.unit;
    if (c.kind == TableColumn::Kind::kText) {
      d["kind"] = "text";
      d["values"] = c.text;
    } else if (c.kind == TableColumn::Kind::kInteger) {
      d["kind"] = "integer";
      py::array_t<std::int64_t> a(static_cast<py::ssize_t>(c.number.size()));
      for (std::size_t i = 0; i < c.number.size(); ++i)
        a.mutable_at(static_cast<py::ssize_t>(i)) =
            static_cast<std::int64_t>(c.number[i]);
      d["values"] = a;
    } else {
      d["kind"] = "real";
      d["values"] = to_array(c.number, 1);
    }
    columns.append(d);
  }
  py::dict d;
  d["columns"] = columns;
  d["rows"] = t.rows;
  d["complete"] = t.complete;
  d["not_run"] = t.not_run;
  return d;
}

// The checks of Study(path) without reading the rows: the file exists, is not being
// written and is a run file (ConfigError otherwise).
void check_study(const std::string& path, bool probe) {
  py::gil_scoped_release release;
  check_readable_study(path);
  // Damage that would crash HDF5 (and h5py after it) in this process: ConfigError
  // (issue 38.9). The probe is a forked child that only reads.
  if (probe) probe_readable(path);
}

// What quadmc.open() opens: "rare" (quadmc rare), "worst" (quadmc worst) or "study"
// (anything else: Study() then checks it), after the damage probe (ConfigError).
std::string file_kind(const std::string& path) {
  py::gil_scoped_release release;
  if (!file_exists(path)) return "study";  // Study() says what is missing
  check_not_being_written(path);
  probe_readable(path);
  if (is_rare_file(path)) return "rare";
  if (is_worst_file(path)) return "worst";
  return "study";
}

py::dict variants() {
  py::dict d;
  for (const auto& p : plant_names()) d[py::str(p)] = variant_names(parse_plant(p));
  return d;
}

py::list keys() {
  py::list l;
  for (const SettingKey& k : setting_keys()) {
    py::dict d;
    d["key"] = k.key;
    d["default"] = k.default_value;
    d["unit"] = "";
    d["doc"] = k.doc;
    d["choices"] = std::vector<std::string>{};
    l.append(d);
  }
  for (const auto& p : scenario_params()) {
    py::dict d;
    d["key"] = p.key();
    d["default"] = default_text(p);
    d["unit"] = p.unit;
    d["doc"] = p.doc;
    d["choices"] = p.choices;
    l.append(d);
  }
  return l;
}

}  // namespace
}  // namespace quadmc

PYBIND11_MODULE(_quadmc, m) {
  using namespace quadmc;
  m.doc() = "quadmc engine (use the quadmc package, not this module)";
  h5::silence_errors();
  static py::exception<ConfigError> config_error(m, "ConfigError", PyExc_ValueError);
  static py::exception<OutputError> output_error(m, "OutputError", PyExc_OSError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ConfigError& e) {
      config_error(shorten_quoted(e.what()).c_str());
    } catch (const OutputError& e) {
      output_error(shorten_quoted(e.what()).c_str());
    } catch (const h5::Error& e) {
      output_error(shorten_quoted(e.what()).c_str());
    } catch (const std::invalid_argument& e) {
      config_error(shorten_quoted(e.what()).c_str());
    } catch (const Interrupted& e) {
      PyErr_SetString(PyExc_KeyboardInterrupt, e.what());
    } catch (const H5::Exception&) {
      output_error(shorten_quoted(h5::current_exception_message()).c_str());
    }
  });
  m.attr("__version__") = std::string(kVersion);
  m.attr("git_commit") = std::string(kGitCommit);
  m.def("simulate", &simulate, py::arg("config"), py::arg("variant"), py::arg("sets"),
        py::arg("sample"), py::arg("point"), py::arg("out"), py::arg("command_line"));
  m.def("run", &run, py::arg("config"), py::arg("sets"), py::arg("samples"),
        py::arg("seed"), py::arg("threads"), py::arg("out"), py::arg("mode"),
        py::arg("requirements"), py::arg("progress"), py::arg("warn"),
        py::arg("command_line"));
  m.def("read_table", &read_table, py::arg("path"));
  m.def("check_study", &check_study, py::arg("path"), py::arg("probe") = true);
  m.def("file_kind", &file_kind, py::arg("path"));
  m.def("holm_adjust", &holm_adjust, py::arg("p"));
  m.def("variants", &variants);
  m.def("keys", &keys);
  bind_controllers(m);
  m.def("samplers", [] { return sampler_names(); });
  m.def("distributions", [] { return distribution_signatures(); });
}
