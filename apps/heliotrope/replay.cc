#include "apps/heliotrope/replay.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <vector>

#include "apps/heliotrope/common.h"
#include "apps/heliotrope/replay_assets.h"
#include "heliotrope/io/files.h"
#include "heliotrope/io/format.h"
#include "heliotrope/io/json.h"
#include "heliotrope/math/angles.h"
#include "heliotrope/sensor/pyramid_sensor.h"

namespace heliotrope::cli {
namespace {

namespace fs = std::filesystem;

// The columns the page reads, by name (trace.csv has more).
enum Col {
  kT,
  kAlphaTrue,
  kAlphaEst,
  kSunX,
  kSunY,
  kSunZ,
  kWx,
  kWy,
  kWz,
  kQw,
  kQx,
  kQy,
  kQz,
  kMode,
  kLit,
  kFuel,
  kFraction,
  kFdir,
  kI1,
  kI2,
  kI3,
  kI4,
  kThrusters,
  kMoonX,
  kMoonY,
  kMoonZ,
  kMoonR,
  kEarthX,
  kEarthY,
  kEarthZ,
  kEarthR,
  kColumns
};
constexpr std::array<const char*, kColumns> kNames = {"t_s",
                                                      "alpha_true_deg",
                                                      "alpha_est_deg",
                                                      "sun_b_x",
                                                      "sun_b_y",
                                                      "sun_b_z",
                                                      "w_x_deg_s",
                                                      "w_y_deg_s",
                                                      "w_z_deg_s",
                                                      "q_w",
                                                      "q_x",
                                                      "q_y",
                                                      "q_z",
                                                      "mode",
                                                      "lit",
                                                      "fuel_kg",
                                                      "sun_fraction",
                                                      "fdir",
                                                      "i_1",
                                                      "i_2",
                                                      "i_3",
                                                      "i_4",
                                                      "thrusters",
                                                      "moon_b_x",
                                                      "moon_b_y",
                                                      "moon_b_z",
                                                      "moon_radius_deg",
                                                      "earth_b_x",
                                                      "earth_b_y",
                                                      "earth_b_z",
                                                      "earth_radius_deg"};

// The largest magnitude a trace's number may have: none that a run writes comes near it
// (a rate that large has ended the run as diverged).
constexpr double kLargest = 1e15;
// How far from 1 the length of a trace's unit vector or quaternion may be (they are written
// in shortest round-trip form: 1e-15 is what they show).
constexpr double kUnitTolerance = 1e-6;

// Splits `line` at commas into `fields` (views into it).
void SplitFields(std::string_view line, std::vector<std::string_view>* fields) {
  fields->clear();
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    fields->push_back(line.substr(start, comma == std::string_view::npos ? comma : comma - start));
    if (comma == std::string_view::npos) return;
    start = comma + 1;
  }
}

// One trace, read: where each column is, and the errors that name the place.
class TraceReader {
 public:
  TraceReader(std::string_view csv, std::string_view name) : csv_(csv), name_(name) {
    if (csv_.starts_with("\xEF\xBB\xBF")) csv_.remove_prefix(3);  // a UTF-8 byte-order mark
    const std::size_t end = csv_.find('\n');
    if (end == std::string_view::npos) Fail(1, "has no header line and no rows");
    std::vector<std::string_view> header;
    SplitFields(Line(0, end), &header);
    for (std::size_t c = 0; c < kColumns; ++c) {
      const auto at = std::find(header.begin(), header.end(), kNames[c]);
      if (at == header.end()) {
        throw UsageError(
            fmt::format("--trace {}: no column {} in its header: give a trace.csv that `heliotrope "
                        "simulate --out` (or `plant --out`) wrote",
                        ShownPath(std::string(name_)), kNames[c]));
      }
      index_[c] = static_cast<std::size_t>(at - header.begin());
    }
    width_ = header.size();
    next_ = end + 1;
  }

  // The next row's fields, false at the end (blank lines at the end are no rows).
  bool Next() {
    if (csv_.find_first_not_of("\r\n", std::min(next_, csv_.size())) == std::string_view::npos) {
      return false;
    }
    std::size_t end = csv_.find('\n', next_);
    if (end == std::string_view::npos) end = csv_.size();
    const std::string_view line = Line(next_, end);
    next_ = end + 1;
    ++line_;
    if (line.empty()) Fail(line_, "is empty");
    SplitFields(line, &fields_);
    if (fields_.size() != width_) {
      Fail(line_, fmt::format("has {} fields, the header {}", fields_.size(), width_));
    }
    return true;
  }

  std::string_view Text(Col c) const { return fields_[index_[c]]; }

  // A finite number of at most kLargest; nothing for an empty field where `optional`.
  std::optional<double> Number(Col c, bool optional = false) const {
    const std::string_view text = Text(c);
    if (text.empty() && optional) return std::nullopt;
    double value = 0.0;
    if (!io::ParseNumber(text, &value) || !std::isfinite(value)) {
      Fail(line_, fmt::format("{} = '{}' is not a finite number", kNames[c], io::Shorten(text)));
    }
    if (std::abs(value) > kLargest) {
      Fail(line_,
           fmt::format("{} = {} is beyond ±{:g}, which no run writes", kNames[c], value, kLargest));
    }
    return value;
  }

  // A number lo..hi.
  double NumberIn(Col c, double lo, double hi) const {
    const double value = *Number(c);
    if (value < lo || value > hi) {
      Fail(line_, fmt::format("{} = {} is not allowed: {}..{}", kNames[c], value, lo, hi));
    }
    return value;
  }

  // The unit vector of the columns first..first + 2 (to kUnitTolerance).
  Eigen::Vector3d Unit(Col first) const {
    const Eigen::Vector3d v(*Number(first), *Number(static_cast<Col>(first + 1)),
                            *Number(static_cast<Col>(first + 2)));
    if (!(std::abs(v.norm() - 1.0) <= kUnitTolerance)) {
      Fail(line_, fmt::format("{}..{} is not a unit vector: its length is {}", kNames[first],
                              kNames[first + 2], v.norm()));
    }
    return v.normalized();
  }

  [[noreturn]] void Fail(long line, const std::string& why) const {
    throw UsageError(
        fmt::format("--trace {}: line {} {}", ShownPath(std::string(name_)), line, why));
  }
  long line() const { return line_; }

 private:
  std::string_view Line(std::size_t begin, std::size_t end) const {
    std::string_view line = csv_.substr(begin, end - begin);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    return line;
  }

  std::string_view csv_, name_;
  std::array<std::size_t, kColumns> index_{};
  std::size_t width_ = 0, next_ = 0;
  long line_ = 1;
  std::vector<std::string_view> fields_;
};

// `value` rounded to `decimals` decimals (the page's numbers: short, and still exact to
// far below what the eye sees).
double Round(double value, int decimals) {
  const double scale = std::pow(10.0, decimals);
  const double scaled = value * scale;
  return std::abs(scaled) < 1e300 ? std::round(scaled) / scale : value;
}

io::Json Point(const Eigen::Vector3d& v) {
  return io::Json::array({Round(v.x(), 5), Round(v.y(), 5), Round(v.z(), 5)});
}

// The row's mode: one of the controller's.
std::string_view Mode(const TraceReader& reader) {
  const std::string_view text = reader.Text(kMode);
  for (control::Mode mode : {control::Mode::kRateDamping, control::Mode::kSearch,
                             control::Mode::kTurn, control::Mode::kHold, control::Mode::kWait}) {
    if (text == control::ModeName(mode)) return text;
  }
  reader.Fail(reader.line(), fmt::format("mode = '{}' is not one of rate_damping, search, turn, "
                                         "hold, wait",
                                         io::Shorten(text)));
}

// The row's fault-management state: "ok" or its findings, lower-case letters, digits, '_'
// and '+' (fault::FdirStateText).
std::string_view FdirState(const TraceReader& reader) {
  const std::string_view text = reader.Text(kFdir);
  const bool plain = !text.empty() && std::all_of(text.begin(), text.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '+';
  });
  if (!plain) {
    reader.Fail(reader.line(),
                fmt::format("fdir = '{}' is not a fault-management state (lower-case "
                            "letters, digits, '_' and '+')",
                            io::Shorten(text)));
  }
  return text;
}

// The index of `text` in `names`, adding it when new.
int IndexOf(std::vector<std::string>* names, std::string_view text) {
  const auto at = std::find(names->begin(), names->end(), text);
  if (at != names->end()) return static_cast<int>(at - names->begin());
  names->emplace_back(text);
  return static_cast<int>(names->size() - 1);
}

// The firing thrusters' mask from "none" or "3+9" (numbered from 1, at most `count`).
std::uint32_t ThrusterMask(const TraceReader& reader, int count) {
  const std::string_view text = reader.Text(kThrusters);
  if (text == "none") return 0;
  std::uint32_t mask = 0;
  std::size_t start = 0;
  int last = 0;
  while (start <= text.size()) {
    const std::size_t plus = std::min(text.find('+', start), text.size());
    const std::string_view item = text.substr(start, plus - start);
    int k = 0;
    if (!io::ParseNumber(item, &k) || item.starts_with('0') || k < 1 || k > 32 || k <= last) {
      reader.Fail(reader.line(), fmt::format("thrusters = '{}' is not 'none' or thruster numbers "
                                             "from 1, increasing, joined by '+'",
                                             io::Shorten(text)));
    }
    last = k;
    if (k > count) {
      reader.Fail(reader.line(),
                  fmt::format("fires thruster {}, but the configuration has {}: give the run's "
                              "own --config and --set",
                              k, count));
    }
    mask |= 1U << (k - 1);
    start = plus + 1;
  }
  return mask;
}

// The body's half-sizes [m]: the thrusters' farthest positions along each axis (an axis
// with none: half the largest).
Eigen::Vector3d BodyHalfSizes(const sim::Scenario& s) {
  Eigen::Vector3d half = Eigen::Vector3d::Zero();
  for (const dynamics::Thruster& t : s.thrusters) half = half.cwiseMax(t.position_B.cwiseAbs());
  const double largest = std::max(half.maxCoeff(), 0.5);
  for (int k = 0; k < 3; ++k) half[k] = std::max(half[k], 0.5 * largest);
  return half;
}

// The sensor's pyramid in B, scaled to the scene (the body's largest half-size 1): for each
// face, its apex and the two base corners it shares with its neighbours. The faces are the
// planes through the apex with the sensor's normals; the base lies where they cross the
// base plane, turned into B by the mount and set where the boresight (+X in S, α's axis)
// leaves the body.
io::Json Pyramid(const sim::Scenario& s, const Eigen::Vector3d& half_scene) {
  const sensor::PyramidSensor sensor(s.sensor);
  const std::array<Eigen::Vector3d, 4>& n = sensor.normals();
  std::array<int, 4> order = {0, 1, 2, 3};  // the faces by their normals' azimuth about X
  std::sort(order.begin(), order.end(), [&n](int a, int b) {
    return std::atan2(n[a].z(), n[a].y()) < std::atan2(n[b].z(), n[b].y());
  });
  // Corner between faces a and b (apex at x = 1): n·p = n_x on x = 0 for both.
  std::array<Eigen::Vector2d, 4> corner;  // (y, z); corner[j]: after order[j], before order[j+1]
  double reach = 0.0;
  for (std::size_t j = 0; j < 4; ++j) {
    const Eigen::Vector3d& a = n[order[j]];
    const Eigen::Vector3d& b = n[order[(j + 1) % 4]];
    Eigen::Matrix2d m;
    m << a.y(), a.z(), b.y(), b.z();
    corner[j] = m.fullPivLu().solve(Eigen::Vector2d(a.x(), b.x()));
    reach = std::max(reach, corner[j].norm());
  }
  const double size = 0.3 / std::max(reach, 1e-9);  // the base's half-diagonal: 0.3
  const Eigen::Vector3d boresight_B = s.sensor_mount.R_BS * Eigen::Vector3d::UnitX();
  double to_surface = 1e9;  // where the boresight's ray from the centre leaves the box
  for (int k = 0; k < 3; ++k) {
    if (std::abs(boresight_B[k]) > 1e-12) {
      to_surface = std::min(to_surface, half_scene[k] / std::abs(boresight_B[k]));
    }
  }
  const Eigen::Vector3d base_B = boresight_B * to_surface;
  const auto in_B = [&](const Eigen::Vector3d& p_S) -> Eigen::Vector3d {
    return base_B + s.sensor_mount.R_BS * (p_S * size);
  };
  io::Json faces = io::Json::array();
  for (int face = 0; face < 4; ++face) faces.push_back(nullptr);
  for (std::size_t j = 0; j < 4; ++j) {
    const Eigen::Vector2d& before = corner[(j + 3) % 4];
    const Eigen::Vector2d& after = corner[j];
    faces[static_cast<std::size_t>(order[j])] = {Point(in_B(Eigen::Vector3d::UnitX())),
                                                 Point(in_B({0.0, before.x(), before.y()})),
                                                 Point(in_B({0.0, after.x(), after.y()}))};
  }
  return {{"faces", faces}, {"boresight", Point(boresight_B)}, {"base", Point(base_B)}};
}

io::Json Geometry(const sim::Scenario& s) {
  const Eigen::Vector3d half_m = BodyHalfSizes(s);
  const double scale = 1.0 / half_m.maxCoeff();  // scene units per metre
  const Eigen::Vector3d half_scene = half_m * scale;
  io::Json thrusters = io::Json::array();
  for (const dynamics::Thruster& t : s.thrusters) {
    thrusters.push_back({Point(t.position_B * scale), Point(t.direction_B)});
  }
  return {{"half_size", Point(half_scene)},
          {"metres_per_unit", Round(1.0 / scale, 6)},
          {"sensor", Pyramid(s, half_scene)},
          {"target", Point(s.control.e_target_B.normalized())},
          {"thrusters", thrusters}};
}

// Each decimal place the page keeps.
constexpr int kAngleDecimals = 4;  // [deg]
constexpr int kRateDecimals = 6;   // [deg/s]
constexpr int kFuelDecimals = 7;   // [kg]
constexpr int kUnitDecimals = 6;   // quaternions, directions, currents, fractions
constexpr int kTimeDecimals = 6;   // [s]

// One trace row, as the page uses it.
struct Sample {
  double t_s;
  std::array<double, 4> q;  // q_NB, scalar first, unit
  Eigen::Vector3d sun_B;    // unit
  double fraction;
  std::array<double, 4> currents;     // [I_max]
  std::uint32_t thrusters;            // bit k: thruster k + 1 fires
  int mode, fdir, lit;                // mode and fdir: indices into Trace's names
  std::array<double, 4> moon, earth;  // direction in B and radius [deg]; all 0: not known
  double alpha_true_deg;
  std::optional<double> alpha_est_deg;
  Eigen::Vector3d w_deg_s;
  double fuel_kg;
};

// A trace, read and checked.
struct Trace {
  std::vector<Sample> rows;
  std::vector<std::string> modes, fdir_states;  // each word once, in order of appearance
  bool any_moon = false, any_earth = false;
};

// A body in view, from its four columns from `first`: all four, or none (then all 0).
std::array<double, 4> BodyInView(const TraceReader& reader, int first, bool* any) {
  std::array<double, 4> v{0.0, 0.0, 0.0, 0.0};
  int given = 0;
  for (int k = 0; k < 4; ++k) given += reader.Text(static_cast<Col>(first + k)).empty() ? 0 : 1;
  if (given == 0) return v;
  if (given != 4) {
    reader.Fail(reader.line(), fmt::format("has {} of {}..{}: all four or none", given,
                                           kNames[first], kNames[first + 3]));
  }
  const Eigen::Vector3d direction = reader.Unit(static_cast<Col>(first));
  v = {direction.x(), direction.y(), direction.z(),
       reader.NumberIn(static_cast<Col>(first + 3), 1e-12, 90.0)};
  *any = true;
  return v;
}

// Every row of `csv`, checked (TraceReader names the line and the column of a bad one).
Trace ReadTrace(std::string_view csv, std::string_view name, int thruster_count) {
  TraceReader reader(csv, name);
  Trace trace;
  while (reader.Next()) {
    Sample r{};
    r.t_s = *reader.Number(kT);
    if (!trace.rows.empty() && r.t_s < trace.rows.back().t_s) {
      reader.Fail(reader.line(), fmt::format("goes back in time: t_s = {} after {}", r.t_s,
                                             trace.rows.back().t_s));
    }
    Eigen::Quaterniond q(*reader.Number(kQw), *reader.Number(kQx), *reader.Number(kQy),
                         *reader.Number(kQz));
    if (!(std::abs(q.norm() - 1.0) <= kUnitTolerance)) {
      reader.Fail(reader.line(),
                  fmt::format("q_w..q_z is not a unit quaternion: its norm is {}", q.norm()));
    }
    q.normalize();
    r.q = {q.w(), q.x(), q.y(), q.z()};
    r.sun_B = reader.Unit(kSunX);
    r.fraction = reader.NumberIn(kFraction, 0.0, 1.0);
    for (int k = 0; k < 4; ++k) r.currents[k] = *reader.Number(static_cast<Col>(kI1 + k));
    r.thrusters = ThrusterMask(reader, thruster_count);
    r.mode = IndexOf(&trace.modes, Mode(reader));
    r.fdir = IndexOf(&trace.fdir_states, FdirState(reader));
    const double lit = reader.NumberIn(kLit, 0.0, 4.0);
    if (lit != std::floor(lit))
      reader.Fail(reader.line(), fmt::format("lit = {} is not 0..4", lit));
    r.lit = static_cast<int>(lit);
    r.moon = BodyInView(reader, kMoonX, &trace.any_moon);
    r.earth = BodyInView(reader, kEarthX, &trace.any_earth);
    r.alpha_true_deg = *reader.Number(kAlphaTrue);
    r.alpha_est_deg = reader.Number(kAlphaEst, true);
    r.w_deg_s = {*reader.Number(kWx), *reader.Number(kWy), *reader.Number(kWz)};
    r.fuel_kg = *reader.Number(kFuel);
    trace.rows.push_back(r);
  }
  if (trace.rows.empty()) reader.Fail(2, "is missing: the trace has a header and no rows");
  return trace;
}

// Empty, or why the trace looks like another run's: its first row is not where the
// scenario's run starts (another case, another configuration). Such a trace is drawn with
// the scenario's geometry: said, not refused (a plant's trace, an edited configuration).
std::string OtherRunWarning(const Trace& trace, const sim::Scenario& scenario,
                            std::string_view name) {
  const Sample& first = trace.rows.front();
  const Eigen::Quaterniond q(first.q[0], first.q[1], first.q[2], first.q[3]);
  const double turned_rad = q.angularDistance(scenario.q_NB.normalized());
  const double rate_off_deg_s =
      (first.w_deg_s - RadToDeg(1.0) * scenario.w_NB_B).cwiseAbs().maxCoeff();
  if (turned_rad <= 1e-6 && rate_off_deg_s <= 1e-6) return "";
  return fmt::format(
      "--trace {}: its first row is not where this configuration's run starts (attitude {:.3g} "
      "deg away, rate {:.3g} deg/s): the page draws this configuration's spacecraft; give the "
      "run's own --config, --set and --case",
      ShownPath(std::string(name)), RadToDeg(turned_rad), rate_off_deg_s);
}

// The plots' data: every row.
io::Json PlotsJson(const Trace& trace) {
  io::Json t = io::Json::array(), alpha_true = io::Json::array(), alpha_est = io::Json::array(),
           wx = io::Json::array(), wy = io::Json::array(), wz = io::Json::array(),
           fuel = io::Json::array();
  for (const Sample& r : trace.rows) {
    t.push_back(Round(r.t_s, kTimeDecimals));
    alpha_true.push_back(Round(r.alpha_true_deg, kAngleDecimals));
    alpha_est.push_back(r.alpha_est_deg ? io::Json(Round(*r.alpha_est_deg, kAngleDecimals))
                                        : io::Json(nullptr));
    wx.push_back(Round(r.w_deg_s.x(), kRateDecimals));
    wy.push_back(Round(r.w_deg_s.y(), kRateDecimals));
    wz.push_back(Round(r.w_deg_s.z(), kRateDecimals));
    fuel.push_back(Round(r.fuel_kg, kFuelDecimals));
  }
  return {{"t", t},
          {"alpha_true_deg", alpha_true},
          {"alpha_est_deg", alpha_est},
          {"w_deg_s", {wx, wy, wz}},
          {"fuel_kg", fuel}};
}

// The scene's frames: at most `frames` evenly spaced rows, the first and the last always;
// each with every thruster that fired since the frame before.
io::Json SceneJson(const Trace& trace, long frames) {
  const std::vector<Sample>& rows = trace.rows;
  const std::size_t n = rows.size();
  const std::size_t count = std::min(n, static_cast<std::size_t>(frames));
  io::Json f_row = io::Json::array(), f_q = io::Json::array(), f_sun = io::Json::array(),
           f_fraction = io::Json::array(), f_i = io::Json::array(), f_thr = io::Json::array(),
           f_mode = io::Json::array(), f_fdir = io::Json::array(), f_lit = io::Json::array(),
           f_moon = io::Json::array(), f_earth = io::Json::array();
  std::size_t covered = 0;  // rows before this one are in an earlier frame
  for (std::size_t j = 0; j < count; ++j) {
    const std::size_t i = count == 1 ? n - 1
                                     : static_cast<std::size_t>(std::llround(
                                           static_cast<double>(j) * static_cast<double>(n - 1) /
                                           static_cast<double>(count - 1)));
    std::uint32_t fired = 0;
    for (std::size_t k = covered; k <= i; ++k) fired |= rows[k].thrusters;
    covered = i + 1;
    const Sample& r = rows[i];
    f_row.push_back(i);
    for (double v : r.q) f_q.push_back(Round(v, kUnitDecimals));
    for (int k = 0; k < 3; ++k) f_sun.push_back(Round(r.sun_B[k], kUnitDecimals));
    f_fraction.push_back(Round(r.fraction, kUnitDecimals));
    for (double v : r.currents) f_i.push_back(Round(v, kUnitDecimals));
    f_thr.push_back(fired);
    f_mode.push_back(r.mode);
    f_fdir.push_back(r.fdir);
    f_lit.push_back(r.lit);
    for (int k = 0; k < 4; ++k) {
      const int decimals = k < 3 ? kUnitDecimals : kAngleDecimals;
      if (trace.any_moon) f_moon.push_back(Round(r.moon[k], decimals));
      if (trace.any_earth) f_earth.push_back(Round(r.earth[k], decimals));
    }
  }
  io::Json scene = {{"row", f_row},           {"q", f_q},       {"sun", f_sun},
                    {"fraction", f_fraction}, {"i", f_i},       {"thrusters", f_thr},
                    {"mode", f_mode},         {"fdir", f_fdir}, {"lit", f_lit}};
  if (trace.any_moon) scene["moon"] = f_moon;
  if (trace.any_earth) scene["earth"] = f_earth;
  return scene;
}

// `text` with each character that `replacement` gives a text for replaced by that text.
template <typename Replacement>
std::string Escaped(std::string_view text, Replacement replacement) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    const std::string_view instead = replacement(c);
    if (instead.empty()) {
      out += c;
    } else {
      out += instead;
    }
  }
  return out;
}

// The page template with its fields {{NAME}} filled in one pass (no value is searched for a
// field): the title (HTML-escaped), three.js, its controls, `data` and the page's script.
std::string FilledPage(const std::string& title_text, const io::Json& data) {
  // Inlined in a <script> element: no '<' may close it (JSON has '<' only in strings).
  const std::string json =
      Escaped(data.dump(), [](char c) -> std::string_view { return c == '<' ? "\\u003c" : ""; });
  const std::string title = Escaped(title_text, [](char c) -> std::string_view {
    switch (c) {
      case '<':
        return "&lt;";
      case '>':
        return "&gt;";
      case '&':
        return "&amp;";
      default:
        return "";
    }
  });
  const std::string_view page_template = replay_assets::kPage;
  std::string page;
  page.reserve(page_template.size() + replay_assets::kThree.size() + json.size() + title.size());
  std::size_t at = 0;
  while (true) {
    const std::size_t open = page_template.find("{{", at);
    if (open == std::string_view::npos) break;
    const std::size_t close = page_template.find("}}", open);
    const std::string_view field = page_template.substr(open + 2, close - open - 2);
    page += page_template.substr(at, open - at);
    if (field == "TITLE") {
      page += title;
    } else if (field == "THREE") {
      page += replay_assets::kThree;
    } else if (field == "CONTROLS") {
      page += replay_assets::kControls;
    } else if (field == "DATA") {
      page += json;
    } else if (field == "APP") {
      page += replay_assets::kApp;
    } else {
      throw std::logic_error("replay.html: an unknown field");
    }
    at = close + 2;
  }
  page += page_template.substr(at);
  return page;
}

}  // namespace

std::string ReplayPage(const sim::Scenario& scenario, std::string_view trace_csv,
                       std::string_view trace_name, const ReplayText& text, long frames,
                       std::string* warning) {
  if (frames < kReplayMinFrames || frames > kReplayMaxFrames) {
    throw UsageError(fmt::format("--frames {} is not allowed: {}..{}", frames, kReplayMinFrames,
                                 kReplayMaxFrames));
  }
  const Trace trace = ReadTrace(trace_csv, trace_name, static_cast<int>(scenario.thrusters.size()));
  if (warning != nullptr) *warning = OtherRunWarning(trace, scenario, trace_name);
  return FilledPage(text.title, {{"title", text.title},
                                 {"command", text.command},
                                 {"i_max", scenario.sensor.i_max},
                                 {"modes", trace.modes},
                                 {"fdir_states", trace.fdir_states},
                                 {"geometry", Geometry(scenario)},
                                 {"plots", PlotsJson(trace)},
                                 {"frames", SceneJson(trace, frames)}});
}

std::size_t WriteReplay(const sim::Scenario& scenario, const std::string& trace_path,
                        const std::string& out_path, const ReplayText& text, long frames) {
  std::error_code error;
  if (fs::equivalent(trace_path, out_path, error)) {
    throw UsageError(fmt::format("--out {} is the trace itself: give the page another path",
                                 ShownPath(out_path)));
  }
  std::string csv;
  try {
    csv = io::ReadRegularFile(trace_path);
  } catch (const io::FileError& e) {
    throw UsageError(fmt::format("--trace {}: {}", ShownPath(trace_path), e.what()));
  }
  std::string warning;
  const std::string page = ReplayPage(scenario, csv, trace_path, text, frames, &warning);
  if (!warning.empty()) fmt::print(stderr, "heliotrope: warning: {}\n", warning);
  WriteFileAtomically(out_path, page);
  return page.size();
}

}  // namespace heliotrope::cli
