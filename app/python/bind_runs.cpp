// Runs (app/sim): scenarios read as the command line reads them (app/files, with overrides as
// `--set`), run in a mode with the GIL released, the summary from the function that writes
// summary.json and the time series from the text of timeseries.csv; comparisons and sweeps.

#include <pybind11/stl.h>

#include <charconv>
#include <chrono>
#include <csignal>
#include <future>
#include <thread>

#include "app/files/scenario_overrides.hpp"
#include "app/files/sweep.hpp"
#include "app/python/bindings.hpp"
#include "app/python/numpy_io.hpp"
#include "app/sim/batch.hpp"
#include "app/sim/interrupt.hpp"
#include "app/sim/run.hpp"

namespace nsq::python {
namespace {

namespace fs = std::filesystem;
using ScenarioPtr = std::shared_ptr<const app::Scenario>;

// nsq.Scenario: a scenario read and checked, shared read-only by the runs made from it.
struct ScenarioHandle {
  ScenarioPtr scenario;
};

// nlohmann JSON as Python objects (dicts keep the key order).
py::object to_python(const nlohmann::ordered_json& value) {
  switch (value.type()) {
    case nlohmann::json::value_t::null:
      return py::none();
    case nlohmann::json::value_t::boolean:
      return py::bool_(value.get<bool>());
    case nlohmann::json::value_t::number_integer:
    case nlohmann::json::value_t::number_unsigned:
      return py::int_(value.get<long long>());
    case nlohmann::json::value_t::number_float:
      return py::float_(value.get<double>());
    case nlohmann::json::value_t::string:
      return py::str(value.get<std::string>());
    case nlohmann::json::value_t::array: {
      py::list list;
      for (const auto& item : value)
        list.append(to_python(item));
      return std::move(list);
    }
    case nlohmann::json::value_t::object: {
      py::dict dict;
      for (const auto& [key, item] : value.items())
        dict[py::str(key)] = to_python(item);
      return std::move(dict);
    }
    default:
      return py::none();
  }
}

// timeseries.csv's text as a dict column -> float64 array of shape (rows,): the numbers the
// file holds, parsed back exactly (%.9g, NaN as "nan").
py::dict timeseries_columns(const std::string& csv) {
  const size_t header_end = csv.find('\n');
  std::vector<std::string> names;
  std::stringstream header(csv.substr(0, header_end));
  for (std::string name; std::getline(header, name, ',');)
    names.push_back(name);
  const size_t rows = static_cast<size_t>(std::count(csv.begin(), csv.end(), '\n')) - 1;
  std::vector<py::array_t<double>> columns;
  std::vector<double*> data;
  for (size_t c = 0; c < names.size(); ++c) {
    columns.emplace_back(static_cast<py::ssize_t>(rows));
    data.push_back(columns.back().mutable_data());
  }
  const char* p = csv.data() + header_end + 1;
  const char* end = csv.data() + csv.size();
  for (size_t r = 0; r < rows; ++r) {
    for (size_t c = 0; c < names.size(); ++c) {
      const std::from_chars_result parsed = std::from_chars(p, end, data[c][r]);
      if (parsed.ec != std::errc()) throw std::runtime_error("time series: unreadable number");
      p = parsed.ptr + 1;  // past ',' or '\n'
    }
  }
  py::dict out;
  for (size_t c = 0; c < names.size(); ++c)
    out[py::str(names[c])] = columns[c];
  return out;
}

// The Python value `value` as YAML text, for an override: JSON is YAML (json.dumps).
std::string yaml_text(const py::handle& value) {
  return py::module_::import("json").attr("dumps")(value).cast<std::string>();
}

std::vector<app::ScenarioOverride> overrides_from(const py::object& overrides) {
  std::vector<app::ScenarioOverride> out;
  if (overrides.is_none()) return out;
  for (const auto& [key, value] : overrides.cast<py::dict>())
    out.push_back({py::str(key).cast<std::string>(), yaml_text(value)});
  return out;
}

core::AvoidanceMode parse_mode(const std::string& name) {
  const std::optional<core::AvoidanceMode> mode = core::parse_avoidance_mode(name);
  if (!mode) {
    throw py::value_error("mode: '" + name +
                          "' is not a mode (expected none, unprojected, projected, full)");
  }
  return *mode;
}

std::vector<core::AvoidanceMode> parse_modes(const py::object& modes, const app::Scenario& s) {
  if (modes.is_none()) return s.avoidance.modes;
  std::vector<core::AvoidanceMode> out;
  for (const py::handle& name : modes.cast<py::sequence>()) {
    const core::AvoidanceMode mode = parse_mode(name.cast<std::string>());
    if (std::find(out.begin(), out.end(), mode) != out.end())
      throw py::value_error("modes: '" + name.cast<std::string>() + "' is given twice");
    out.push_back(mode);
  }
  if (out.empty()) throw py::value_error("modes: expected at least one mode");
  return out;
}

// Every 256 ticks (RunOptions::between_ticks): Python's pending signals, with the GIL taken
// for that moment; a KeyboardInterrupt (Ctrl-C) raised by its handler stops the run.
void check_python_signals() {
  py::gil_scoped_acquire acquire;
  if (PyErr_CheckSignals() != 0) throw py::error_already_set();
}

// True on Python's main thread, the only one its signal handlers run on (call with the GIL).
bool on_main_thread() {
  const py::module_ threading = py::module_::import("threading");
  return threading.attr("current_thread")().is(threading.attr("main_thread")());
}

// nsq.RunResult: one run's summary (summary.json's dict) and time series.
struct RunResult {
  std::string mode;
  py::dict summary;
  py::object timeseries;  // dict of arrays, or None
};

// One run in `mode`, writing its files into `out` when not empty; `json`, when set, receives
// the summary as summary.json holds it.
RunResult run_mode(const app::Scenario& scenario, core::AvoidanceMode mode, const fs::path& out,
                   bool timeseries, nlohmann::ordered_json* json = nullptr) {
  std::string csv;
  app::RunOptions options;
  options.out_dir = out;
  options.timeseries = timeseries ? &csv : nullptr;
  // Only the main thread sees signals: runs in other threads never take the GIL back.
  if (on_main_thread()) options.between_ticks = check_python_signals;
  std::optional<app::RunSummary> summary;
  {
    py::gil_scoped_release release;
    summary = app::run_scenario(scenario, mode, options);
  }
  const nlohmann::ordered_json doc = app::summary_json(*summary, scenario);
  if (json != nullptr) *json = doc;
  RunResult result{core::mode_name(mode), to_python(doc).cast<py::dict>(), py::none()};
  if (timeseries) result.timeseries = timeseries_columns(csv);
  return result;
}

py::dict compare(const ScenarioHandle& handle, const py::object& modes, const py::object& out,
                 bool timeseries) {
  const ScenarioPtr& scenario = handle.scenario;
  const fs::path dir = out.is_none() ? fs::path() : fs::path(out.cast<std::string>());
  nlohmann::ordered_json comparison;  // comparison.json, as nsq compare writes it
  comparison["scenario"] = scenario->name;
  comparison["modes"] = nlohmann::ordered_json::object();
  py::dict results;
  for (core::AvoidanceMode mode : parse_modes(modes, *scenario)) {
    const fs::path mode_dir = dir.empty() ? fs::path() : dir / core::mode_name(mode);
    RunResult result = run_mode(*scenario, mode, mode_dir, timeseries,
                                &comparison["modes"][core::mode_name(mode)]);
    const py::str key(result.mode);
    results[key] = py::cast(std::move(result));
  }
  if (!dir.empty()) app::write_file_atomically(dir / "comparison.json", comparison.dump(2) + "\n");
  return results;
}

// Runs `work` (which polls app::interrupt_signal()) on a thread of its own, the GIL released,
// while this thread checks Python's signals every 50 ms: on a KeyboardInterrupt the work is
// asked to stop through app::set_interrupt_signal, as SIGINT asks `nsq sweep`.
template <typename Work>
auto run_interruptible(Work&& work) {
  py::gil_scoped_release release;
  auto future = std::async(std::launch::async, std::forward<Work>(work));
  while (future.wait_for(std::chrono::milliseconds(50)) != std::future_status::ready) {
    py::gil_scoped_acquire acquire;
    if (PyErr_CheckSignals() != 0) {
      py::error_already_set error;
      app::set_interrupt_signal(SIGINT);
      {
        py::gil_scoped_release wait;
        future.wait();
      }
      app::set_interrupt_signal(0);
      throw error;
    }
  }
  return future.get();
}

py::list sweep(const std::string& file, int jobs, const py::object& out,
               const py::object& overrides) {
  if (jobs < 1) throw py::value_error("jobs: expected at least 1");
  const fs::path dir = out.is_none() ? fs::path() : fs::path(out.cast<std::string>());
  const std::vector<app::ScenarioOverride> list = overrides_from(overrides);
  const app::Sweep sweep = load_file(file, [&] {
    py::gil_scoped_release release;
    return app::load_sweep(file, list);
  });
  std::vector<app::BatchItem> items;
  std::vector<app::BatchRun> runs;
  app::BatchOptions options;
  options.jobs = jobs;
  options.out_dir = dir;
  options.write_timeseries = false;
  const std::vector<app::BatchResult> results = run_interruptible([&] {
    // As `nsq sweep` expands and runs it (app/cli/batch_cli.cpp).
    const std::vector<std::vector<app::SweepValue>> points = app::sweep_points(sweep);
    items.resize(points.size());
    app::parallel_for(points.size(), jobs, [&](size_t i) {
      items[i].file = sweep.file;
      items[i].scenario = app::sweep_variant(sweep, points[i], i);
      items[i].name = items[i].scenario->name;
      items[i].modes = sweep.modes;
      items[i].extra = app::sweep_cells(sweep, points[i], *items[i].scenario);
    });
    runs = app::batch_runs(items);
    return app::run_batch(items, runs, options);
  });
  if (!dir.empty()) {
    app::write_batch_summary(dir, app::batch_table(items, runs, results, app::sweep_columns(sweep)),
                             app::batch_manifest("sweep", sweep.name, items, runs, options.shard));
  }
  const std::vector<std::string> columns = app::sweep_columns(sweep);
  py::list rows;
  for (const app::BatchResult& result : results) {
    const app::BatchItem& item = items[runs[result.run].item];
    py::dict row, parameters;
    row["name"] = item.name;
    const std::optional<core::AvoidanceMode>& mode = runs[result.run].mode;
    row["mode"] = mode ? py::object(py::str(core::mode_name(*mode))) : py::none();
    row["status"] = app::status_name(result.status);
    row["error"] = result.error;
    for (size_t c = 0; c < columns.size(); ++c)
      parameters[py::str(columns[c])] = item.extra[c];
    row["parameters"] = parameters;
    row["summary"] =
        result.summary ? to_python(app::summary_json(*result.summary, *item.scenario)) : py::none();
    rows.append(row);
  }
  return rows;
}

ScenarioHandle load_scenario(const std::string& path, const py::object& overrides) {
  const std::vector<app::ScenarioOverride> list = overrides_from(overrides);
  return {load_file(path, [&] {
    py::gil_scoped_release release;
    return std::make_shared<const app::Scenario>(app::load_scenario(path, list));
  })};
}

py::list mode_names(const std::vector<core::AvoidanceMode>& modes) {
  py::list names;
  for (core::AvoidanceMode mode : modes)
    names.append(core::mode_name(mode));
  return names;
}

void bind_scenario(py::module_& m) {
  using S = ScenarioHandle;
  py::class_<S>(m, "Scenario", "A scenario file, read and checked as `nsq validate` does.")
      .def_property_readonly(
          "name", [](const S& s) { return s.scenario->name; },
          "The scenario's name (default: the file's stem).")
      .def_property_readonly(
          "file", [](const S& s) { return s.scenario->file; }, "The scenario file, as given.")
      .def_property_readonly(
          "description", [](const S& s) { return s.scenario->description; },
          "The file's description.")
      .def_property_readonly(
          "content_hash", [](const S& s) { return s.scenario->content_hash; },
          "FNV-1a of the file's bytes (and the overrides), as summary.json's.")
      .def_property_readonly(
          "modes", [](const S& s) { return mode_names(s.scenario->avoidance.modes); },
          "avoidance.modes: what compare runs by default.")
      .def_property_readonly(
          "duration", [](const S& s) { return s.scenario->simulation.duration; },
          "Simulated time, s.")
      .def_property_readonly(
          "dt", [](const S& s) { return s.scenario->simulation.dt; }, "Step, s.")
      .def_property_readonly(
          "log_rate", [](const S& s) { return s.scenario->simulation.log_rate; },
          "Time-series samples per second, Hz.")
      .def_property_readonly(
          "q0", [](const S& s) { return vector_array(s.scenario->robot.q0); },
          "Initial joint positions, shape (n,), rad.")
      .def_property_readonly(
          "model",
          [](const S& s) {
            const std::shared_ptr<const core::Model> model(s.scenario, &s.scenario->model);
            return ModelHandle{model, model->link_index(s.scenario->robot.ee),
                               s.scenario->robot.urdf};
          },
          "The plant's robot model (robot.urdf, with robot.payload).")
      .def("__repr__", [](const S& s) { return "nsq.Scenario('" + s.scenario->file + "')"; });
}

}  // namespace

void bind_runs(py::module_& m) {
  bind_scenario(m);
  py::class_<RunResult>(m, "RunResult", "One run: its summary and its time series.")
      .def_readonly("mode", &RunResult::mode, "The avoidance mode.")
      .def_readonly("summary", &RunResult::summary,
                    "summary.json's keys and values (dict, in the file's order).")
      .def_readonly(
          "timeseries", &RunResult::timeseries,
          "timeseries.csv as a dict column -> float64 array of shape (samples,), one\n"
          "entry per logged sample (README \"Time-series columns\"); None when not kept.");
  m.def("load_scenario", &load_scenario, py::arg("path"), py::arg("overrides") = py::none(),
        "Reads and checks the scenario file `path` (scenarios/README.md). `overrides`: a dict\n"
        "KEY -> value set before the checks, KEY a dotted path ('simulation.duration',\n"
        "'obstacles.0.motion.velocity'), as `nsq run --set KEY=VALUE` does. FileNotFoundError\n"
        "when `path` does not exist, ValueError `FILE:LINE: key: expected ...` when it is bad.");
  m.def(
      "run",
      [](const ScenarioHandle& s, const std::string& mode, const py::object& out, bool timeseries) {
        const fs::path dir = out.is_none() ? fs::path() : fs::path(out.cast<std::string>());
        return run_mode(*s.scenario, parse_mode(mode), dir, timeseries);
      },
      py::arg("scenario"), py::arg("mode") = "projected", py::arg("out") = py::none(),
      py::arg("timeseries") = true,
      "Runs the scenario in `mode` ('none', 'unprojected', 'projected', 'full') as `nsq run`\n"
      "does, the GIL released: a RunResult. Writes nothing unless `out` names a folder, which\n"
      "then gets timeseries.csv, summary.json, poses.csv and geometry.json. Ctrl-C raises\n"
      "KeyboardInterrupt within 256 ticks (an interrupted run writes nothing).");
  m.def("compare", &compare, py::arg("scenario"), py::arg("modes") = py::none(),
        py::arg("out") = py::none(), py::arg("timeseries") = true,
        "Runs the scenario in each of `modes` (default: its avoidance.modes) as `nsq compare`\n"
        "does: a dict mode -> RunResult. With `out`: OUT/MODE/... and OUT/comparison.json.");
  m.def("sweep", &sweep, py::arg("path"), py::arg("jobs") = 1, py::arg("out") = py::none(),
        py::arg("overrides") = py::none(),
        "Runs the sweep file `path` on `jobs` threads as `nsq sweep` does: a list of dicts, one\n"
        "per run in summary.csv's order, with name, mode, status ('ok', 'failed', ...), error,\n"
        "parameters (the sweep.KEY cells, with sweep.travel_m for an approach) and summary (dict,\n"
        "or None). With `out`: each run's summary.json, summary.csv and batch.json (the\n"
        "statistics are `nsq sweep`'s).\n"
        "`overrides`: a dict {KEY: value} set on the base scenario, as `nsq sweep --set`.");
}

}  // namespace nsq::python
