// The Python module `heliotrope` (docs/python.md): bindings only — each function loads the
// configuration as the CLI does, calls the library, and hands back numpy arrays and dicts.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "heliotrope/io/config.h"
#include "heliotrope/sensor/pyramid_sensor.h"

namespace py = pybind11;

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
  throw py::value_error(fmt::format("set['{}']: a {} is not a configuration value; give a bool, "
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
    throw py::value_error("set: give a dict {\"key\": value} or a list of \"key=value\" strings, not one string");
  }
  for (const py::handle item : set) {
    if (!py::isinstance<py::str>(item)) throw py::value_error("set: every item of the list is a \"key=value\" string");
    out.push_back(item.cast<std::string>());
  }
  return out;
}

// The configuration, as `--config` and `--set` give it to the CLI; its errors as ValueError.
io::Config Load(const std::optional<std::string>& config, const py::object& set) {
  try {
    return io::LoadConfig(config, SetArguments(set));
  } catch (const io::ConfigError& error) {
    throw py::value_error(error.what());
  }
}

// The sensor frame's directions → the four currents, one C++ loop, without the GIL.
py::array_t<double> Currents(const py::array_t<double, py::array::c_style | py::array::forcecast>& sun_s,
                             const std::optional<std::string>& config, const py::object& set) {
  const io::Config loaded = Load(config, set);
  const sensor::PyramidSensor sensor(loaded.sensor);
  if (sun_s.ndim() != 2 || sun_s.shape(1) != 3) {
    throw py::value_error(fmt::format("sun_s: an (N, 3) array of directions in the sensor frame, not "
                                      "an array of shape ({})",
                                      fmt::join(std::vector<py::ssize_t>(sun_s.shape(), sun_s.shape() + sun_s.ndim()), ", ")));
  }
  const py::ssize_t n = sun_s.shape(0);
  py::array_t<double> out({n, py::ssize_t{4}});
  const double* in = sun_s.data();
  double* currents = out.mutable_data();
  std::optional<std::string> error;
  {
    const py::gil_scoped_release release;
    for (py::ssize_t i = 0; i < n; ++i) {
      const Eigen::Vector3d v(in[3 * i], in[3 * i + 1], in[3 * i + 2]);
      const std::optional<Eigen::Vector3d> unit = TryNormalize(v);
      if (!unit) {
        error = fmt::format("sun_s[{}] = ({}, {}, {}) {}", i, v.x(), v.y(), v.z(),
                            v.allFinite() ? "is zero; give a non-zero direction"
                                          : "has a non-finite component; all three must be finite");
        break;
      }
      const sensor::Currents c = sensor::MeasureCurrents(sensor, *unit);
      for (int k = 0; k < 4; ++k) currents[4 * i + k] = c[static_cast<std::size_t>(k)];
    }
  }
  if (error) throw py::value_error(*error);
  return out;
}

// Every key's value as `heliotrope config --set ...` prints it, as a nested dict (the TOML
// values read by Python's tomllib).
py::dict Config(const std::optional<std::string>& config, const py::object& set) {
  const io::Config loaded = Load(config, set);
  std::string document;
  for (const io::ResolvedKey& key : loaded.resolved) document += key.key + " = " + key.value + "\n";
  return py::module_::import("tomllib").attr("loads")(document).cast<py::dict>();
}

}  // namespace
}  // namespace heliotrope::python

PYBIND11_MODULE(heliotrope, m) {
  using namespace heliotrope::python;
  m.doc() = "heliotrope: the four-cell pyramid sun sensor, its Sun-direction estimators, the "
            "constant solar orientation and its Monte Carlo campaign (docs/python.md).";
  m.def("currents", &Currents, py::arg("sun_s"), py::arg("config") = py::none(),
        py::arg("set") = py::none(),
        "currents(sun_s, config=None, set=None) -> ndarray (N, 4)\n\n"
        "The four cells' currents [I_max] for an (N, 3) array of Sun directions in the sensor "
        "frame S (+X the boresight; rows need not be unit, but a zero or non-finite row raises "
        "ValueError). config: a TOML file as --config; set: a dict {\"sensor.alpha_m_deg\": 72.0} "
        "or a list of \"key=value\" strings as --set.");
  m.def("config", &Config, py::arg("config") = py::none(), py::arg("set") = py::none(),
        "config(config=None, set=None) -> dict\n\n"
        "The merged configuration as a nested dict: every key with its value as `heliotrope "
        "config` prints it, in the file's units (e.g. sensor.alpha_m_deg in degrees).");
}
