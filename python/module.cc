// The Python module `heliotrope` (docs/python.md): bindings only — each function loads the
// configuration as the CLI does, calls the library, and hands back numpy arrays and dicts.

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <limits>
#include <numeric>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <thread>
#include <variant>
#include <vector>

#include "heliotrope/campaign/runner.h"
#include "heliotrope/campaign/summary.h"
#include "heliotrope/core/parallel.h"
#include "heliotrope/core/parameter_error.h"
#include "heliotrope/estimation/registry.h"
#include "heliotrope/io/campaign_json.h"
#include "heliotrope/io/cases_csv.h"
#include "heliotrope/io/config.h"
#include "heliotrope/io/format.h"
#include "heliotrope/io/json.h"
#include "heliotrope/io/recovery.h"
#include "heliotrope/io/run_json.h"
#include "heliotrope/io/table.h"
#include "heliotrope/io/trace_csv.h"
#include "heliotrope/math/angles.h"
#include "heliotrope/sensor/pyramid_sensor.h"

namespace py = pybind11;
using namespace pybind11::literals;

namespace heliotrope::python {
namespace {

// `set` as the CLI's --set arguments: a list of "key=value" strings, or a dict whose values are
// written as TOML (bool, int, float, str, or a list of them).
std::string TomlValue(const py::handle& value, const std::string& key) {
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::int_>(value)) return py::str(value).cast<std::string>();
  if (py::isinstance<py::float_>(value)) return py::repr(value).cast<std::string>();
  if (py::isinstance<py::str>(value)) {
    // A TOML basic string: the quotes and the backslash escaped.
    std::string out = "\"";
    for (char c : value.cast<std::string>()) {
      if (c == '"' || c == '\\') out += '\\';
      out += c;
    }
    return out + "\"";
  }
  if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    std::vector<std::string> items;
    for (const py::handle item : value) items.push_back(TomlValue(item, key));
    return fmt::format("[{}]", fmt::join(items, ", "));
  }
  throw py::value_error(
      fmt::format("set['{}']: a {} is not a configuration value; give a bool, "
                  "a number, a string or a list of them",
                  key, py::type::of(value).attr("__name__").cast<std::string>()));
}

std::vector<std::string> SetArguments(const py::object& set) {
  std::vector<std::string> out;
  if (set.is_none()) return out;
  if (py::isinstance<py::dict>(set)) {
    for (const auto& [key, value] : set.cast<py::dict>()) {
      const std::string name = py::str(key).cast<std::string>();
      out.push_back(name + "=" + TomlValue(value, name));
    }
    return out;
  }
  if (py::isinstance<py::str>(set)) {
    throw py::value_error(
        "set: give a dict {\"key\": value} or a list of \"key=value\" strings, not one string");
  }
  for (const py::handle item : set) {
    if (!py::isinstance<py::str>(item))
      throw py::value_error("set: every item of the list is a \"key=value\" string");
    out.push_back(item.cast<std::string>());
  }
  return out;
}

// The configuration, as `--config`, `--set` and `--estimator` give it to the CLI; its errors
// as ValueError, its warnings as Python warnings (the CLI's go to stderr).
struct Loaded {
  io::Config config;
  std::vector<std::string> sets;  // as --set arguments, for the rerun commands
};

Loaded Load(const std::optional<std::string>& config, const py::object& set,
            const std::optional<std::string>& estimator = std::nullopt) {
  Loaded out{{}, SetArguments(set)};
  std::vector<std::string> sets = out.sets;
  if (estimator) {
    try {
      estimation::ValidateEstimatorName(*estimator);
    } catch (const ParameterError& error) {
      throw py::value_error(fmt::format("estimator: '{}' is not allowed: {}",
                                        io::Shorten(*estimator), error.allowed()));
    }
    sets.push_back("estimator.name=" + *estimator);
  }
  try {
    out.config = io::LoadConfig(config, sets);
  } catch (const io::ConfigError& error) {
    throw py::value_error(error.what());
  }
  for (const std::string& warning : out.config.warnings) {
    if (PyErr_WarnEx(PyExc_UserWarning, warning.c_str(), 1) < 0) throw py::error_already_set();
  }
  return out;
}

// The worker threads of a call: `threads`, or all cores for 0.
int Threads(long threads) {
  if (threads < 0 || threads > kMaxThreads) {
    throw py::value_error(
        fmt::format("threads = {} is not allowed: 0 (all cores) .. {}", threads, kMaxThreads));
  }
  if (threads > 0) return static_cast<int>(threads);
  return static_cast<int>(std::max(1U, std::thread::hardware_concurrency()));
}

// Rows per task when the rows of one call are shared among the cores.
constexpr long kRowsPerTask = 1L << 15;

// Calls work(begin, end) for the rows [0, n) in tasks of kRowsPerTask, on all cores.
template <typename Fn>
void ForRowTasks(long n, const Fn& work) {
  ParallelFor((n + kRowsPerTask - 1) / kRowsPerTask, Threads(0), [&](long task) {
    const long begin = task * kRowsPerTask;
    work(begin, std::min(n, begin + kRowsPerTask));
  });
}

// A seed argument, checked as --seed is: 0..kMaxSeed.
void CheckSeed(std::uint64_t seed) {
  if (seed > static_cast<std::uint64_t>(io::kMaxSeed)) {
    throw py::value_error(fmt::format("seed = {} is not allowed: 0..{}", seed, io::kMaxSeed));
  }
}

// The library's errors for what the caller gave, as ValueError.
template <typename Fn>
auto Checked(const Fn& fn) {
  try {
    return fn();
  } catch (const ParameterError& error) {
    throw py::value_error(error.what());
  } catch (const io::ConfigError& error) {
    throw py::value_error(error.what());
  }
}

// An (N, columns) C-ordered float64 array's shape, checked; `name` for the message.
py::ssize_t Rows(const py::array_t<double, py::array::c_style | py::array::forcecast>& a,
                 py::ssize_t columns, const char* name, const char* what) {
  if (a.ndim() != 2 || a.shape(1) != columns) {
    throw py::value_error(
        fmt::format("{}: an (N, {}) array of {}, not an array of shape ({})", name, columns, what,
                    fmt::join(std::vector<py::ssize_t>(a.shape(), a.shape() + a.ndim()), ", ")));
  }
  return a.shape(0);
}

using Input = py::array_t<double, py::array::c_style | py::array::forcecast>;

// The sensor frame's directions → the four currents: sensor::MeasureCurrentsRows on the
// cores, without the GIL.
py::array_t<double> Currents(const Input& sun_s, const std::optional<std::string>& config,
                             const py::object& set) {
  const Loaded loaded = Load(config, set);
  const sensor::PyramidSensor sensor(loaded.config.sensor);
  const py::ssize_t n = Rows(sun_s, 3, "sun_s", "directions in the sensor frame");
  py::array_t<double> out({n, py::ssize_t{4}});
  const double* in = sun_s.data();
  double* currents = out.mutable_data();
  std::atomic<long> first_bad{n};
  {
    const py::gil_scoped_release release;
    ForRowTasks(n, [&](long begin, long end) {
      const long rows = end - begin;
      const std::optional<long> bad =
          sensor::MeasureCurrentsRows(sensor, {in + 3 * begin, static_cast<std::size_t>(3 * rows)},
                                      {currents + 4 * begin, static_cast<std::size_t>(4 * rows)});
      if (!bad) return;
      long now = first_bad.load();
      while (begin + *bad < now && !first_bad.compare_exchange_weak(now, begin + *bad)) {
      }
    });
  }
  if (first_bad < n) {
    const long i = first_bad;
    const Eigen::Vector3d v(in[3 * i], in[3 * i + 1], in[3 * i + 2]);
    throw py::value_error(
        fmt::format("sun_s[{}] = ({}, {}, {}) {}", i, v.x(), v.y(), v.z(),
                    v.allFinite() ? "is zero; give a non-zero direction"
                                  : "has a non-finite component; all three must be finite"));
  }
  return out;
}

// Every key's value as `heliotrope config --set ...` prints it, as a nested dict (the TOML
// values read by Python's tomllib).
py::dict Config(const std::optional<std::string>& config, const py::object& set) {
  const Loaded loaded = Load(config, set);
  std::string document;
  for (const io::ResolvedKey& key : loaded.config.resolved) {
    document += key.key + " = " + key.value + "\n";
  }
  return py::module_::import("tomllib").attr("loads")(document).cast<py::dict>();
}

// A JSON document as Python objects (the CLI's --json, read back by Python's json).
py::object FromJson(const io::Json& json) {
  return py::module_::import("json").attr("loads")(io::WriteJson(json));
}

// The statuses' names, indexed by EstimateStatus.
py::object StatusNames() {
  py::list names;
  for (int k = 0; k <= static_cast<int>(estimation::EstimateStatus::kCoasting); ++k) {
    names.append(std::string(estimation::StatusName(static_cast<estimation::EstimateStatus>(k))));
  }
  return py::module_::import("numpy").attr("array")(names);
}

// Four currents per row → the estimates, as `recover --json` gives each row.
py::dict Recover(const Input& currents, const std::optional<std::string>& estimator,
                 const std::optional<std::string>& config, const py::object& set) {
  const Loaded loaded = Load(config, set, estimator);
  const io::Recoverer recoverer = Checked([&] { return io::Recoverer(loaded.config); });
  const py::ssize_t n = Rows(currents, 4, "currents", "readings i1..i4 [I_max]");
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  py::array_t<double> sun_s({n, py::ssize_t{3}});
  py::array_t<double> alpha_deg(n), phi_deg(n), spread_deg(n), residual(n);
  py::array_t<std::int64_t> lit(n);
  py::array_t<std::uint8_t> status(n);
  py::array_t<bool> unique(n);
  const double* in = currents.data();
  double* s = sun_s.mutable_data();
  double *alpha = alpha_deg.mutable_data(), *phi = phi_deg.mutable_data();
  double *spread = spread_deg.mutable_data(), *miss = residual.mutable_data();
  std::int64_t* lit_out = lit.mutable_data();
  std::uint8_t* status_out = status.mutable_data();
  bool* unique_out = unique.mutable_data();
  {
    const py::gil_scoped_release release;
    ForRowTasks(n, [&](long begin, long end) {
      for (long i = begin; i < end; ++i) {
        const sensor::Currents c{in[4 * i], in[4 * i + 1], in[4 * i + 2], in[4 * i + 3]};
        const io::Recovery r = recoverer.Recover(c);
        const estimation::SunEstimate& e = r.estimate;
        const bool ok = e.ok();
        for (int k = 0; k < 3; ++k) s[3 * i + k] = ok ? e.sun_S[k] : kNaN;
        alpha[i] = ok ? RadToDeg(e.alpha()) : kNaN;
        phi[i] = ok ? RadToDeg(e.phi()) : kNaN;
        lit_out[i] = e.lit;
        status_out[i] = static_cast<std::uint8_t>(e.status);
        const bool listed = ok && e.n_candidates > 0;  // the fits that list the others
        unique_out[i] = listed && e.unique;
        spread[i] = listed ? RadToDeg(e.spread_rad) : kNaN;
        miss[i] = ok || e.status == estimation::EstimateStatus::kInconsistent ? r.residual : kNaN;
      }
    });
  }
  py::dict out;
  out["sun_s"] = sun_s;
  out["alpha_deg"] = alpha_deg;
  out["phi_deg"] = phi_deg;
  out["lit"] = lit;
  out["status"] = StatusNames().attr("take")(status);
  out["unique"] = unique;
  out["spread_deg"] = spread_deg;
  out["residual"] = residual;
  return out;
}

// A table's rows as a dict of 1-D arrays, one per column, named as the CSV's header:
// integers as int64, seeds as uint64, flags as bool, numbers as float64 (NaN for an empty
// field), texts as str.
template <typename Row>
py::dict Table(std::span<const io::Column<Row>> columns, const std::vector<Row>& rows) {
  const auto n = static_cast<py::ssize_t>(rows.size());
  // The column's cells as an array of T, each read by get.
  const auto array = [&]<typename T>(const io::Column<Row>& column, T (*get)(const io::Cell&)) {
    py::array_t<T> a(n);
    T* out = a.mutable_data();
    for (const Row& row : rows) *out++ = get(column.value(row));
    return a;
  };
  py::dict out;
  for (const io::Column<Row>& column : columns) {
    const std::string name(column.name);
    switch (column.kind) {
      case io::CellKind::kInteger:
        out[name.c_str()] = array(
            column, +[](const io::Cell& c) -> std::int64_t { return std::get<long>(c); });
        break;
      case io::CellKind::kSeed:
        out[name.c_str()] = array(
            column, +[](const io::Cell& c) { return std::get<std::uint64_t>(c); });
        break;
      case io::CellKind::kFlag:
        out[name.c_str()] = array(
            column, +[](const io::Cell& c) { return std::get<bool>(c); });
        break;
      case io::CellKind::kReal:
        out[name.c_str()] = array(
            column, +[](const io::Cell& c) {
              return std::holds_alternative<double>(c) ? std::get<double>(c)
                                                       : std::numeric_limits<double>::quiet_NaN();
            });
        break;
      case io::CellKind::kText: {
        py::list texts;
        for (const Row& row : rows) texts.append(std::get<std::string>(column.value(row)));
        out[name.c_str()] = py::module_::import("numpy").attr("array")(texts, "dtype"_a = "str");
        break;
      }
    }
  }
  return out;
}

// One run, as `simulate --json` (and --case K [--seed S]); with `trace`, trace.csv's columns.
py::dict Simulate(const std::optional<std::string>& config, const py::object& set, bool trace,
                  const std::optional<long>& case_index, const std::optional<std::uint64_t>& seed) {
  const Loaded loaded = Load(config, set);
  const io::Config& c = loaded.config;
  if (seed && !case_index) throw py::value_error("seed goes with case=K (a campaign's case)");
  if (case_index && *case_index < 0) {
    throw py::value_error(fmt::format("case = {} is not allowed: a case number >= 0", *case_index));
  }
  if (seed) CheckSeed(*seed);
  const sim::Scenario scenario = Checked([&] {
    sim::Scenario s = case_index ? campaign::MakeCase(c.scenario, c.dispersion,
                                                      seed.value_or(c.campaign_seed), *case_index)
                                 : c.scenario;
    sim::ValidateScenario(s);
    return s;
  });
  std::vector<sim::TraceRow> rows;
  sim::RunResult result;
  {
    const py::gil_scoped_release release;
    result =
        trace ? sim::RunSimulation(scenario, [&](const sim::TraceRow& row) { rows.push_back(row); })
              : sim::RunSimulation(scenario);
  }
  py::dict out = FromJson(io::RunSummaryJson(scenario, result));
  if (trace) out["trace"] = Table(io::TraceColumns(), rows);
  return out;
}

// A campaign, as `heliotrope campaign`: the cases in case order, and summary.json. Ctrl-C
// stops it between cases (KeyboardInterrupt).
py::dict Campaign(const std::optional<long>& cases_arg,
                  const std::optional<std::uint64_t>& seed_arg, long threads_arg,
                  const std::optional<std::string>& config, const py::object& set) {
  const Loaded loaded = Load(config, set);
  const io::Config& c = loaded.config;
  const long cases = cases_arg.value_or(c.cases);
  if (cases < 1 || cases > io::kMaxCases) {
    throw py::value_error(fmt::format("cases = {} is not allowed: 1..{}", cases, io::kMaxCases));
  }
  const std::uint64_t seed = seed_arg.value_or(c.campaign_seed);
  CheckSeed(seed);
  const int threads = Threads(threads_arg);
  Checked([&] { sim::ValidateScenario(c.scenario); });
  std::vector<long> todo(static_cast<std::size_t>(cases));
  std::iota(todo.begin(), todo.end(), 0L);
  std::vector<campaign::CaseRecord> records(static_cast<std::size_t>(cases));
  double simulated_s = 0.0;
  // Polled between cases: a pending Ctrl-C, looked for on the calling thread when it is
  // Python's main thread (the one its signal handlers run on), at most every 0.1 s.
  std::atomic<bool> interrupted{false};
  const std::thread::id caller = std::this_thread::get_id();
  const py::module_ threading = py::module_::import("threading");
  const bool main_thread = threading.attr("current_thread")().is(threading.attr("main_thread")());
  auto last_look = std::chrono::steady_clock::now();
  const auto stop = [&] {
    if (main_thread && std::this_thread::get_id() == caller && !interrupted &&
        std::chrono::steady_clock::now() - last_look > std::chrono::milliseconds(100)) {
      last_look = std::chrono::steady_clock::now();
      const py::gil_scoped_acquire acquire;
      if (PyErr_CheckSignals() != 0) interrupted = true;
    }
    return interrupted.load();
  };
  const auto start = std::chrono::steady_clock::now();
  {
    const py::gil_scoped_release release;
    campaign::RunCases(
        c.scenario, c.dispersion, seed, todo, threads,
        [&](const campaign::CaseRecord& r) {
          records[static_cast<std::size_t>(r.case_index)] = r;
          simulated_s += r.sim_time_s;
        },
        stop);
  }
  if (interrupted) throw py::error_already_set();
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const io::CampaignRun run{cases,
                            seed,
                            threads,
                            cases,
                            wall_s,
                            simulated_s,
                            io::RerunArguments(config, loaded.sets, std::nullopt)};
  py::dict out;
  out["cases"] = Table(io::CaseColumns(), records);
  out["summary"] = FromJson(io::CampaignSummaryJson(campaign::Summarize(records), run));
  return out;
}

}  // namespace
}  // namespace heliotrope::python

PYBIND11_MODULE(heliotrope, m) {
  using namespace heliotrope::python;
  m.doc() =
      "heliotrope: the four-cell pyramid sun sensor, its Sun-direction estimators, the constant "
      "solar orientation and its Monte Carlo campaign, from numpy (docs/python.md).\n\n"
      "Every function takes the configuration as the command line does: config, a TOML file "
      "as --config; set, a dict {\"sensor.alpha_m_deg\": 72.0} or a list of \"key=value\" "
      "strings as --set. A bad key or value raises ValueError with the command line's one-line "
      "message, a bad argument ValueError naming it; the configuration's warnings are "
      "UserWarnings. The long calls release the GIL.";
  m.def("currents", &Currents, py::arg("sun_s"), py::arg("config") = py::none(),
        py::arg("set") = py::none(),
        "currents(sun_s, config=None, set=None) -> ndarray (N, 4) of float64\n\n"
        "The four cells' currents i1..i4 [I_max] for an (N, 3) array of Sun directions in the "
        "sensor frame S (+X the boresight). Rows need not be unit; a zero or non-finite row "
        "raises ValueError naming it. Each row equals `heliotrope currents --sun X,Y,Z "
        "--json`'s currents, bit for bit. The rows are shared among the cores.");
  m.def("recover", &Recover, py::arg("currents"), py::arg("estimator") = py::none(),
        py::arg("config") = py::none(), py::arg("set") = py::none(),
        "recover(currents, estimator=None, config=None, set=None) -> dict of arrays\n\n"
        "The Sun direction from each row of an (N, 4) array of currents i1..i4 [I_max], as "
        "`heliotrope recover --currents i1,i2,i3,i4 --json` gives it for that row. estimator: "
        "paper, model, wls or tracking (as --estimator; None: the configuration's "
        "estimator.name, tracking unless set). The keys:\n"
        "  sun_s (N, 3): the unit Sun direction in S; NaN where status is not ok\n"
        "  alpha_deg, phi_deg (N,): its off-boresight angle and azimuth [deg]; NaN where not ok\n"
        "  lit (N,) int64: the faces counted lit\n"
        "  status (N,) str: ok, no_sun, not_finite, negative, over_range, inconsistent\n"
        "  unique (N,) bool: the only direction that fits (the estimators that list the other "
        "fits: model, tracking); False where they list none or the status is not ok\n"
        "  spread_deg (N,): [deg] the largest angle between the fits; NaN where none are listed\n"
        "  residual (N,): [I_max] how far the sensor model is from the currents at the answer "
        "(the best fit's miss when inconsistent); NaN for the other statuses\n"
        "Readings the command line refuses (not_finite, negative, over_range) are rows with "
        "that status here, not errors.");
  m.def("simulate", &Simulate, py::arg("config") = py::none(), py::arg("set") = py::none(),
        py::arg("trace") = false, py::arg("case") = py::none(), py::arg("seed") = py::none(),
        "simulate(config=None, set=None, trace=False, case=None, seed=None) -> dict\n\n"
        "One simulated turn to the Sun and hold, by default the paper's test turn; with case=K "
        "(and seed, default campaign.seed) a campaign's case K. The keys are `heliotrope "
        "simulate --json`'s:\n"
        "  success (bool), acquisition_time_s [s] (start of the success window, counted from "
        "sun_first_visible_s; None on failure), fuel_kg [kg], pulses (thruster firings)\n"
        "  max_alpha_err_deg, max_phi_err_deg, max_angle_err_deg [deg]: the largest recovery "
        "errors over the cycles with an estimate (phi where alpha >= "
        "scenario.phi_err_min_alpha_deg); max_angle_err_after_10s_deg from 10 s after the Sun "
        "is first seen\n"
        "  final_pointing_err_deg [deg], final_rate_deg_s [deg/s] (largest |w_i|) at the end; "
        "sim_time_s [s] simulated\n"
        "  inconsistent_readings: cycles with a reading no direction fits (not steered by)\n"
        "  failure: None, or why the run stopped early (a non-finite state, a rate beyond what the "
        "integration follows)\n"
        "  eclipse_s [s] with the solar disc partly or wholly hidden; sun_first_visible_s [s] "
        "(None if the Sun never shows); "
        "max_reacquisition_after_eclipse_s [s] (None without an eclipse after the first "
        "success)\n"
        "  max_albedo_current [I_max]: the largest current of reflected light on a cell\n"
        "  faults: per injected fault, component, index, kind, start_s, detected_s, isolated\n"
        "  detections: per fault-management decision, component, index, detected_s, isolated\n"
        "With trace=True also \"trace\": a dict of 1-D arrays named as trace.csv's columns, one "
        "element per control cycle (t_s [s], alpha/phi true and estimated [deg] (NaN without an "
        "estimate), sun_b_* (the Sun in B), w_*_deg_s [deg/s], q_* (q_NB, scalar first), mode "
        "(str), lit, fuel_kg [kg] used so far, sun_fraction, fdir (str), albedo_1..4 [I_max], "
        "i_1..4 [I_max] what the cells read, thrusters (str: those firing, '3+9' or 'none'), "
        "moon_b_* and earth_b_* (their directions in B) and moon_radius_deg, earth_radius_deg "
        "(NaN without an orbit)).");
  m.def("campaign", &Campaign, py::arg("cases") = py::none(), py::arg("seed") = py::none(),
        py::arg("threads") = 0, py::arg("config") = py::none(), py::arg("set") = py::none(),
        "campaign(cases=None, seed=None, threads=0, config=None, set=None) -> dict\n\n"
        "The Monte Carlo campaign, as `heliotrope campaign --cases N --seed S --threads T`: "
        "cases (default campaign.cases), seed (default campaign.seed), threads (0: all cores; "
        "the results do not depend on it). Ctrl-C stops it between cases (KeyboardInterrupt). "
        "The keys:\n"
        "  cases: a dict of 1-D arrays named as cases.csv's columns, in case order (case, "
        "seed, success, acquisition_time_s [s] (NaN on failure), fuel_kg, pulses, "
        "sun_in_view_at_start, initial_alpha_deg, initial_rate_deg_s, max_alpha_err_deg, "
        "max_phi_err_deg, final_pointing_err_deg, final_rate_deg_s, sim_time_s, "
        "inconsistent_readings, eclipse_at_start, eclipse_s, orbit_phase_deg and "
        "epoch_offset_s (NaN without an orbit), fault, detected)\n"
        "  summary: the summary.json object (success rates with Wilson 95% intervals, "
        "acquisition time and fuel distributions, by start and by fault class, the worst cases "
        "with the commands that rerun them, the timing of this call)\n"
        "The cases are held in memory (a few hundred bytes each); for campaigns of millions of "
        "cases use the command line, which streams them to cases.csv.");
  m.def("config", &Config, py::arg("config") = py::none(), py::arg("set") = py::none(),
        "config(config=None, set=None) -> dict\n\n"
        "The merged configuration as a nested dict: every key with its value as `heliotrope "
        "config` prints it, in the file's units (e.g. sensor.alpha_m_deg in degrees).");
}
