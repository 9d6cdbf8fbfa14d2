// wam.sim: wam-sim in this process. run(args) takes wam-sim's own options (parse_cli, so every
// option means what it means there and a bad one is wam-sim's own message), runs
// run_simulation with an on_tick hook that keeps every TickRecord, and hands back the log's
// columns and summary.json's text, written by write_summary_json as wam-sim writes it.
//
// The run releases the GIL (the hook calls no Python). With --out DIR it also writes what
// wam-sim writes there: log.csv (unless --no-log) and summary.json, and with --compare one
// folder per controller and compare.md. The options of a served bus (--can, --slcan, --membus)
// need the wam-sim command: a bus master and its pacing are not a function call.
#include <pybind11/stl.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "convert.h"
#include "wam/sim/cli.h"
#include "wam/sim/experiment.h"

namespace wam::python {

namespace {

namespace fs = std::filesystem;
using sim::CliOptions;
using sim::SimConfig;
using sim::SimMetrics;
using sim::TickRecord;

[[noreturn]] void raise_os_error(const std::string& msg) {
  PyErr_SetString(PyExc_OSError, msg.c_str());
  throw py::error_already_set();
}

// One run's results, before they become Python objects (no GIL needed to fill it).
struct RunData {
  std::string controller;
  std::vector<TickRecord> ticks;
  SimMetrics metrics;
  std::string summary_json;
  std::string error;  // run_simulation's when it could not run, or a file's
  bool io_error = false;
};

// The run of one configuration, as wam-sim's run_one has it, without the GIL.
void run_one(const SimConfig& c, const fs::path* dir, bool write_log, RunData* out) {
  out->controller = sim::controller_name(c.controller);
  out->ticks.reserve(static_cast<std::size_t>(c.task.duration_s * c.control_rate_hz) + 2);
  sim::SimHooks hooks;
  hooks.on_tick = [out](const TickRecord& r) { out->ticks.push_back(r); };
  std::ofstream csv;
  if (dir && write_log) {
    csv.open(*dir / "log.csv");
    if (!csv) {
      out->error = "cannot write " + (*dir / "log.csv").string();
      out->io_error = true;
      return;
    }
    hooks.csv = &csv;
  }
  if (!run_simulation(c, hooks, &out->metrics, &out->error)) return;
  std::ostringstream js;
  write_summary_json(js, c, out->metrics);
  out->summary_json = js.str();
  if (dir) {
    std::ofstream f(*dir / "summary.json");
    f << out->summary_json;
    if (!f || (write_log && !csv.flush())) {
      out->error = "writing the output in " + dir->string() + " failed";
      out->io_error = true;
    }
  }
}

// numpy arrays per column, as TickRecord has them.
template <typename Get>
py::array_t<double> column(const std::vector<TickRecord>& t, int width, Get get) {
  py::array_t<double> a = width == 1 ? py::array_t<double>(static_cast<py::ssize_t>(t.size()))
                                     : py::array_t<double>({static_cast<py::ssize_t>(t.size()), static_cast<py::ssize_t>(width)});
  double* d = a.mutable_data();
  for (std::size_t i = 0; i < t.size(); ++i) get(t[i], d + i * static_cast<std::size_t>(width));
  return a;
}
template <int N>
void put(const Vec<double, N>& v, double* d) {
  for (int k = 0; k < N; ++k) d[k] = v(k);
}

py::dict run_dict(const RunData& r) {
  const auto& t = r.ticks;
  py::dict d;
  d["controller"] = r.controller;
  d["t"] = column(t, 1, [](const TickRecord& x, double* o) { *o = x.t; });
  d["q"] = column(t, 4, [](const TickRecord& x, double* o) { put<4>(x.q, o); });
  d["qd"] = column(t, 4, [](const TickRecord& x, double* o) { put<4>(x.qd, o); });
  d["dq"] = column(t, 4, [](const TickRecord& x, double* o) { put<4>(x.dq, o); });
  d["dqd"] = column(t, 4, [](const TickRecord& x, double* o) { put<4>(x.dqd, o); });
  d["tau"] = column(t, 4, [](const TickRecord& x, double* o) { put<4>(x.tau, o); });
  d["fz"] = column(t, 1, [](const TickRecord& x, double* o) { *o = x.fz; });
  d["fz_d"] = column(t, 1, [](const TickRecord& x, double* o) { *o = x.fz_d; });
  d["fz_meas"] = column(t, 1, [](const TickRecord& x, double* o) { *o = x.fz_meas; });
  d["tip"] = column(t, 3, [](const TickRecord& x, double* o) { put<3>(x.tip, o); });
  d["tip_d"] = column(t, 3, [](const TickRecord& x, double* o) { put<3>(x.tip_d, o); });
  d["phi"] = column(t, 1, [](const TickRecord& x, double* o) { *o = x.phi; });
  d["swing"] = column(t, 1, [](const TickRecord& x, double* o) { *o = x.swing; });
  d["swing_d"] = column(t, 1, [](const TickRecord& x, double* o) { *o = x.swing_d; });
  py::array_t<bool> contact(static_cast<py::ssize_t>(t.size()));
  py::array_t<std::uint32_t> status(static_cast<py::ssize_t>(t.size()));
  for (std::size_t i = 0; i < t.size(); ++i) {
    contact.mutable_data()[i] = t[i].in_contact;
    status.mutable_data()[i] = static_cast<std::uint32_t>(t[i].status);
  }
  d["in_contact"] = contact;
  d["status"] = status;
  d["summary_json"] = r.summary_json;
  return d;
}

const char* bus_option(const CliOptions& o) {
  if (!o.can_iface.empty()) return "--can";
  if (!o.slcan.empty()) return "--slcan";
  if (o.membus) return "--membus";
  return nullptr;
}

// (compare, [run dict, ...], compare.md text or None).
py::tuple run(const std::vector<std::string>& args) {
  CliOptions o;
  std::string error;
  if (!sim::parse_cli(args, &o, &error)) throw py::value_error(error);
  if (o.help) throw py::value_error("--help: wam.sim.usage() returns wam-sim's help text");
  if (const char* bus = bus_option(o))
    throw py::value_error(std::string(bus) + " serves the simulated WAM on a bus for a bus master: use the wam-sim command");
  const bool to_dir = std::find(args.begin(), args.end(), "--out") != args.end();
  const fs::path out(o.out_dir);
  if (to_dir && !sim::prepare_output_dir(out, &error)) throw py::value_error(error);

  std::vector<SimConfig> configs;
  if (o.compare) {
    for (sim::ControllerKind k : sim::kAllControllers) {
      configs.push_back(o.sim);
      configs.back().controller = k;
    }
  } else {
    configs.push_back(o.sim);
  }
  std::vector<RunData> runs(configs.size());
  const RunData* failed = nullptr;
  std::string compare_md;
  {
    py::gil_scoped_release release;
    for (std::size_t i = 0; i < configs.size() && !failed; ++i) {
      const fs::path dir = o.compare ? out / sim::controller_name(configs[i].controller) : out;
      if (to_dir && o.compare && !sim::prepare_output_dir(dir, &runs[i].error)) runs[i].io_error = true;
      else run_one(configs[i], to_dir ? &dir : nullptr, o.write_log, &runs[i]);
      if (!runs[i].error.empty()) failed = &runs[i];  // a configuration error is the same for every controller
    }
    if (o.compare && !failed) {
      std::vector<sim::CompareRow> rows;
      for (const RunData& r : runs) rows.push_back({r.controller, r.metrics});
      std::ostringstream md;
      write_compare_markdown(md, o.sim, rows);
      compare_md = md.str();
    }
  }
  if (failed && failed->io_error) raise_os_error(failed->error);
  if (failed) throw std::runtime_error(failed->error);  // the task or the initial pose: wam-sim's exit 1
  if (to_dir && o.compare) {
    std::ofstream md(out / "compare.md");
    md << compare_md;
    if (!md) raise_os_error("cannot write " + (out / "compare.md").string());
  }
  py::list list;
  for (const RunData& r : runs) list.append(run_dict(r));
  return py::make_tuple(o.compare, list, o.compare ? py::object(py::str(compare_md)) : py::object(py::none()));
}

}  // namespace

void bind_sim(py::module_& m) {
  m.def("_run", &run, py::arg("args"));
  m.def("usage", &sim::usage, "wam-sim's --help text: every option wam.sim.run takes.");
  m.attr("LOG_HEADER") = std::string(sim::kLogHeader);
  py::list names;
  for (sim::ControllerKind k : sim::kAllControllers) names.append(sim::controller_name(k));
  m.attr("CONTROLLERS") = names;
}

}  // namespace wam::python
