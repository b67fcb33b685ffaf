// The monitors of fdir.h: cells, gyro, thrusters.

#include "heliotrope/fault/fdir.h"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>

#include "heliotrope/core/parameter_error.h"
#include "heliotrope/core/parameter_ranges.h"
#include "heliotrope/math/angles.h"
#include "heliotrope/sensor/pyramid_sensor.h"

namespace heliotrope::fault {
namespace {

// Whole cycles in `span_s` of `period_s` (1e-9: a span that is a whole number of periods is
// that number).
int Cycles(double span_s, double period_s) {
  return static_cast<int>(std::ceil(span_s / period_s - 1e-9));
}

int Slot(long n) { return static_cast<int>(n % kMaxFdirWindow); }

void AddEvent(FdirState* state, Component component, double t_s) {
  if (state->n_events >= kMaxFdirEvents) return;
  state->events[static_cast<std::size_t>(state->n_events++)] = {component, 0, t_s, false};
}

// The event the last decision on `component` made, or nullptr.
FdirEvent* LastEvent(FdirState* state, Component component) {
  for (int k = state->n_events - 1; k >= 0; --k) {
    FdirEvent& e = state->events[static_cast<std::size_t>(k)];
    if (e.component == component) return &e;
  }
  return nullptr;
}

// The rotation of the frame by w [rad/s] over dt [s], as the quaternion that carries a vector
// in the frame after to the frame before (q ← q · dq).
Eigen::Quaterniond Turn(const Eigen::Vector3d& w, double dt_s) {
  const double angle = w.norm() * dt_s;
  if (!(angle > 0.0)) return Eigen::Quaterniond::Identity();
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, w / w.norm()));
}

// ---- Cells -----------------------------------------------------------------------------

std::uint8_t SuspectBits(const estimation::CellIsolation& iso) {
  std::uint8_t bits = 0;
  for (int n = 0; n < 4; ++n) {
    if (iso.suspect[static_cast<std::size_t>(n)]) bits |= static_cast<std::uint8_t>(1U << n);
  }
  return bits;
}

// Of the suspects in `mask`, the one whose three-cell estimate lies within cell_track of
// `predicted_S`, when exactly one does; -1 otherwise.
int SuspectOnTrack(const FdirModel& model, const sensor::Currents& currents, std::uint8_t mask,
                   const Eigen::Vector3d& predicted_S) {
  int chosen = -1;
  for (int n = 0; n < 4; ++n) {
    if ((mask >> n & 1U) == 0) continue;
    const estimation::SunEstimate e = model.isolator->model().Estimate(currents, n);
    if (!e.ok()) continue;
    double angle = AngleBetween(e.sun_S, predicted_S);
    for (int c = 0; c < e.n_candidates; ++c) {
      angle = std::min(angle, AngleBetween(e.candidates[static_cast<std::size_t>(c)], predicted_S));
    }
    if (angle > model.params.cell_track_rad) continue;
    if (chosen >= 0) return -1;  // two fit: not told
    chosen = n;
  }
  return chosen;
}

void Exclude(FdirState* state, int face) {
  state->excluded_face = face;
  state->flags = static_cast<std::uint16_t>((state->flags & ~kCellSuspect) | kCellExcluded);
  if (FdirEvent* e = LastEvent(state, Component::kCell)) {
    e->index = face + 1;
    e->isolated = true;
  }
}

// The one cell whose reading misses the currents the sensor model gives at `predicted_S` by
// more than cell_miss while the other three miss by less than half of it, else -1. A cell
// that reads less than predicted counts only when the others carry light and read it at
// their predicted scale (within 5%): a Sun dimmed by a penumbra dims them all.
int OffTrackCell(const FdirModel& model, const sensor::Currents& currents,
                 const Eigen::Vector3d& predicted_S) {
  const sensor::Currents expected = sensor::MeasureCurrents(*model.sensor, predicted_S);
  const double i_max = model.sensor->params().i_max;
  int off = -1;
  for (int n = 0; n < 4; ++n) {
    const double miss = std::abs(currents[static_cast<std::size_t>(n)] -
                                 expected[static_cast<std::size_t>(n)]) / i_max;
    if (!(miss <= model.params.cell_miss)) {
      if (off >= 0) return -1;  // two cells off the track: the track is wrong, not a cell
      off = n;
    } else if (miss > 0.5 * model.params.cell_miss) {
      return -1;  // no clear split
    }
  }
  if (off < 0 || currents[static_cast<std::size_t>(off)] > expected[static_cast<std::size_t>(off)])
    return off;  // (dimming never brightens a cell)
  double me = 0.0, ee = 0.0;
  for (int n = 0; n < 4; ++n) {
    if (n == off) continue;
    me += currents[static_cast<std::size_t>(n)] * expected[static_cast<std::size_t>(n)];
    ee += expected[static_cast<std::size_t>(n)] * expected[static_cast<std::size_t>(n)];
  }
  const double floor = model.params.cell_miss * i_max;
  if (!(ee >= floor * floor) || std::abs(me / ee - 1.0) > 0.05) return -1;
  return off;
}

// A reading a dimmed Sun explains: a penumbra dims every cell alike, and the flight software
// does not know the shadow, so a reading inconsistent at full light is no cell's fault if the
// model fits it scaled up by 1/k, for a common k < 1, within the consistency tolerance (of
// the unscaled currents: k × the scaled fit's miss). Dimmed, a Sun near the boresight reads
// like a grazing one, which the model may fit at full light, so the fit is searched over k
// (a grid from the brightest cell's reading at full scale to 1, then a golden-section
// refinement around its best). With three lit faces some k nearly always fits (three
// readings, two angles and k): there only the track tells a cell.
//
// The miss m(k) = k·R(c/k), R the model's best fit to the readings c/k (units of I_max),
// changes slowly with k: R is 1-Lipschitz in the readings (each face's miss is), and c/k moves
// by at most top/(I_max k²) per unit of k, so |m(k) − m(k_j)| <= |k − k_j|·(1 + R) with R
// the larger of the two points' (at most max(m_j/k_j, tolerance/k_min) where m(k) could
// still fit). A grid point's miss above the tolerance thus rules out a band of k around it;
// once the bands cover [k_min, 1], no k fits and the rest of the search is skipped (a dead
// or stuck cell: its miss is large at every k). Otherwise the grid is completed and refined
// as described.
constexpr int kDimGrid = 12;
constexpr double kNoFit = std::numeric_limits<double>::infinity();
constexpr int kDimRefine = 10;
// The grid's points, coarse to fine: the ends, then halves, then the rest.
constexpr std::array<int, kDimGrid> kDimOrder = {0, 11, 6, 3, 9, 1, 2, 4, 5, 7, 8, 10};

bool DimmedSunExplains(const FdirModel& model, const sensor::Currents& currents) {
  const double i_max = model.sensor->params().i_max;
  double top = 0.0;
  for (double i : currents) top = std::max(top, i);
  if (!(top > 0.0) || !(top < i_max)) return false;
  const double tolerance = model.isolator->tolerance();
  const auto miss = [&](double k) {
    sensor::Currents scaled{};
    for (std::size_t n = 0; n < scaled.size(); ++n) scaled[n] = std::min(currents[n] / k, i_max);
    const estimation::SunEstimate e = model.isolator->model().Estimate(scaled);
    return e.ok() || e.status == estimation::EstimateStatus::kInconsistent ? k * e.residual
                                                                            : kNoFit;
  };
  const double k_min = top / i_max;
  const double step = (1.0 - k_min) / kDimGrid;
  std::array<double, kDimGrid> m{};
  std::array<bool, kDimGrid> done{};
  // The half-width of the band of k that grid point j rules out (0: none).
  const auto band = [&](int j) {
    const double mj = m[static_cast<std::size_t>(j)];
    if (!(mj > tolerance) || mj == kNoFit) return 0.0;
    const double k = k_min + step * j;
    return (mj - tolerance) / (1.0 + std::max(mj / k, tolerance / k_min));
  };
  // Whether every k in [lo, hi] lies inside an evaluated point's band.
  const auto covered = [&](double lo, double hi) {
    double reach = lo;  // [lo, reach) is covered
    for (bool grew = true; grew && !(reach > hi);) {
      grew = false;
      for (int j = 0; j < kDimGrid; ++j) {
        if (!done[static_cast<std::size_t>(j)]) continue;
        const double k = k_min + step * j, b = band(j);
        if (k - b < reach && k + b > reach) reach = k + b, grew = true;
      }
    }
    return reach > hi;
  };
  const auto evaluate = [&](int j) {
    m[static_cast<std::size_t>(j)] = miss(k_min + step * j);
    done[static_cast<std::size_t>(j)] = true;
    return m[static_cast<std::size_t>(j)] <= tolerance;
  };
  for (const int j : kDimOrder) {
    if (covered(k_min + step * j, k_min + step * j)) continue;
    if (evaluate(j)) return true;
  }
  if (covered(k_min, 1.0)) return false;
  for (int j = 0; j < kDimGrid; ++j) {  // the whole grid, for its best point
    if (!done[static_cast<std::size_t>(j)] && evaluate(j)) return true;
  }
  int best_j = 0;
  for (int j = 1; j < kDimGrid; ++j) {
    if (m[static_cast<std::size_t>(j)] < m[static_cast<std::size_t>(best_j)]) best_j = j;
  }
  const double best_k = k_min + step * best_j;
  double best = m[static_cast<std::size_t>(best_j)];
  double lo = std::max(k_min, best_k - step), hi = std::min(1.0, best_k + step);
  if (covered(lo, hi)) return false;
  constexpr double kGolden = 0.6180339887498949;
  for (int j = 0; j < kDimRefine && best > tolerance; ++j) {
    const double a = hi - kGolden * (hi - lo), b = lo + kGolden * (hi - lo);
    const double ma = miss(a), mb = miss(b);
    best = std::min(best, std::min(ma, mb));
    if (ma < mb) {
      hi = b;
    } else {
      lo = a;
    }
  }
  return best <= tolerance;
}

void MonitorCells(const FdirModel& model, double t_s, const sensor::Currents& currents,
                  const estimation::SunEstimate& estimate, FdirState* state) {
  if (state->excluded_face >= 0 || model.isolator == nullptr || model.sensor == nullptr) return;
  // The track: the last good fix carried by the gyro, while it is recent.
  const bool tracked =
      state->have_good_fix && t_s - state->good_fix_s <= model.params.cell_track_age_s;
  const Eigen::Vector3d predicted_S =
      state->q.conjugate() * (state->good_fix.q * state->good_fix.s_S);
  const bool good_currents =
      estimate.ok() || estimate.status == estimation::EstimateStatus::kInconsistent ||
      estimate.status == estimation::EstimateStatus::kNoSun;
  std::uint8_t bits = 0;
  if (tracked && good_currents) {
    const int off = OffTrackCell(model, currents, predicted_S);
    if (off >= 0) bits = static_cast<std::uint8_t>(1U << off);
  }
  const bool inconsistent = estimate.status == estimation::EstimateStatus::kInconsistent;
  if (bits == 0 && inconsistent) {
    // (The dimmed-Sun test, the dearer, only for a reading that names suspects.)
    const std::uint8_t suspects = SuspectBits(model.isolator->Isolate(currents));
    if (suspects != 0 && !DimmedSunExplains(model, currents)) bits = suspects;
  }
  if (bits == 0) {
    // No suspect: the count starts again (a cell fault shows in every cycle it can).
    state->cell_count = 0;
    state->flags = static_cast<std::uint16_t>(state->flags & ~kCellSuspect);
    // A good fix: consistent, unique, from three or four faces, and no cell off the track
    // (a track that disagrees with every cell alike is what is wrong: it starts again here).
    const FdirState::Fix& fix = state->fixes[static_cast<std::size_t>(Slot(state->cycles))];
    if (!inconsistent && fix.valid) {
      state->good_fix = fix;
      state->good_fix_s = t_s;
      state->have_good_fix = true;
    }
    return;
  }
  if (state->cell_count == 0) state->cell_mask = 0xF;
  std::uint8_t mask = state->cell_mask & bits;
  if (mask == 0) {  // suspects that contradict the earlier ones: start again from these
    mask = bits;
    state->cell_count = 0;
  }
  state->cell_mask = mask;
  ++state->cell_count;
  if (state->cell_count < model.params.cell_confirm) return;
  if ((state->flags & kCellSuspect) == 0) {
    state->flags |= kCellSuspect;
    // One decision per cell fault: a suspicion that lapses and returns is the same one.
    if (LastEvent(state, Component::kCell) == nullptr) AddEvent(state, Component::kCell, t_s);
  }
  if (std::popcount(mask) == 1) {
    Exclude(state, std::countr_zero(mask));
    return;
  }
  if (!tracked) return;
  const int face = SuspectOnTrack(model, currents, mask, predicted_S);
  if (face >= 0) Exclude(state, face);
}

// ---- Gyro ------------------------------------------------------------------------------

// The rate across the Sun line that turns the fix `old_fix` into `cur` in span_s: the Sun is
// fixed, so in S it turns at −ω; only the part of ω across the Sun line shows.
Eigen::Vector3d RateFromFixes(const Eigen::Vector3d& cur_S, const Eigen::Vector3d& old_S,
                              double span_s) {
  const Eigen::Vector3d c = cur_S.cross(old_S);
  const double sin_angle = c.norm();
  if (!(sin_angle > 0.0)) return Eigen::Vector3d::Zero();
  return c / sin_angle * (std::atan2(sin_angle, cur_S.dot(old_S)) / span_s);
}

// The gyro named faulty, once per run: a correction that did not suffice, and the
// replacement after it, are the same decision.
void RecordGyroDecision(double t_s, FdirState* state) {
  if (LastEvent(state, Component::kGyro) == nullptr) AddEvent(state, Component::kGyro, t_s);
  if (FdirEvent* e = LastEvent(state, Component::kGyro)) e->isolated = true;
}

// The gyro found faulty: rates from the Sun fixes replace it from now on.
void ReplaceGyro(const FdirModel& model, double t_s, FdirState* state) {
  state->flags = static_cast<std::uint16_t>(
      (state->flags & ~(kGyroSuspect | kGyroCorrected)) | kGyroReplaced);
  RecordGyroDecision(t_s, state);
  state->sun_rate_S = Eigen::Vector3d::Zero();  // until a pair of fixes measures it
  state->sun_rate_cycle = state->cycles - 2 * model.sun_rate_window - 1;
}

void MonitorGyro(const FdirModel& model, double t_s, FdirState* state) {
  const FdirState::Fix& cur = state->fixes[static_cast<std::size_t>(Slot(state->cycles))];
  if ((state->flags & kGyroReplaced) != 0) {
    const int m = model.sun_rate_window;
    if (state->cycles < m) return;
    const FdirState::Fix& old = state->fixes[static_cast<std::size_t>(Slot(state->cycles - m))];
    // Carried by the last cycle's commands; across the Sun line, when a pair of fixes spans
    // the window, what the fixes' turn says: the turn θ = ω_start·span + Σ dw_j·(time left
    // after cycle j's command), so ω_start, and now ω_start + Σ dw_j.
    const Eigen::Vector3d& s = cur.s_S;
    state->sun_rate_S += state->dw_cmd_S[static_cast<std::size_t>(Slot(state->cycles - 1))];
    if (cur.valid && old.valid) {
      const double span_s = m * model.period_s;
      Eigen::Vector3d turn = RateFromFixes(cur.s_S, old.s_S, span_s) * span_s;
      Eigen::Vector3d since = Eigen::Vector3d::Zero();
      for (long j = state->cycles - m; j < state->cycles; ++j) {
        const Eigen::Vector3d& dw = state->dw_cmd_S[static_cast<std::size_t>(Slot(j))];
        turn -= dw * ((static_cast<double>(state->cycles - j) - 0.5) * model.period_s);
        since += dw;
      }
      const Eigen::Vector3d across = turn / span_s + since;
      state->sun_rate_S = across - s * s.dot(across) + s * s.dot(state->sun_rate_S);
      state->sun_rate_cycle = state->cycles;
    }
    return;
  }
  const int m = model.gyro_window;
  if (state->cycles < m) return;
  const FdirState::Fix& old = state->fixes[static_cast<std::size_t>(Slot(state->cycles - m))];
  // A cell under suspicion makes the fixes themselves doubtful: no verdict on the gyro then.
  // Only fixes with all four faces lit, within α_gr of the boresight: nearer the field's edge
  // (the baffle's shade from α_M) the estimate's error grows, it jumps wherever a face goes
  // dark or lights, and a faulty cell's reading moves it in ways the cell monitor may not
  // have caught yet (allowing three lit faces blamed the gyro for a cell in 32 of 197
  // faulty-cell cases of the campaign in docs/faults.md).
  if (!cur.valid || !old.valid || state->cell_count > 0 || cur.lit != 0xF || old.lit != 0xF ||
      cur.s_S.x() < model.cos_alpha_gr || old.s_S.x() < model.cos_alpha_gr) {
    return;
  }
  // The fixes' frame came from rates the last correction has since changed: not comparable.
  if (state->cycles - m <= state->gyro_corrected_cycle) return;
  const Eigen::Vector3d predicted_S = cur.q.conjugate() * (old.q * old.s_S);
  const double miss_rad_s = AngleBetween(predicted_S, cur.s_S) / (m * model.period_s);
  if (!(miss_rad_s > model.params.gyro_threshold_rad_s)) {
    state->gyro_over = 0;
    state->flags = static_cast<std::uint16_t>(state->flags & ~kGyroSuspect);
    return;
  }
  ++state->gyro_over;
  state->flags |= kGyroSuspect;
  if (state->gyro_over < model.gyro_confirm) return;
  if (state->gyro_corrections >= kMaxGyroCorrections) {
    ReplaceGyro(model, t_s, state);
    return;
  }
  // A bias b turns the gyro's prediction from the fix by b × span: the rate that turns the
  // fix into the prediction is b across the Sun line, which the correction removes.
  RecordGyroDecision(t_s, state);
  state->gyro_bias_S += RateFromFixes(predicted_S, cur.s_S, m * model.period_s);
  ++state->gyro_corrections;
  state->gyro_corrected_cycle = state->cycles;
  state->gyro_over = 0;
  state->flags = static_cast<std::uint16_t>((state->flags & ~kGyroSuspect) | kGyroCorrected);
}

// ---- Thrusters -------------------------------------------------------------------------

void RestartBalance(FdirState* state) {
  state->balance_n = 0;
  state->thruster_over = 0;
  state->flags = static_cast<std::uint16_t>(state->flags & ~kThrusterSuspect);
}

Eigen::Vector3d GroupAxis(int g) {
  Eigen::Vector3d e = Eigen::Vector3d::Zero();
  e[g / 2] = g % 2 == 0 ? 1.0 : -1.0;
  return e;
}

// The window's balance: the momentum change the gyro saw less the one predicted [N·m·s], the
// window's time [s], and each group's commanded momentum [N·m·s].
struct WindowBalance {
  Eigen::Vector3d residual = Eigen::Vector3d::Zero();
  double span_s = 0.0;
  std::array<double, 6> group_h{};
  double commanded = 0.0;  ///< Σ group_h
};

WindowBalance Balance(const FdirModel& model, const FdirState& state) {
  const int m = model.thruster_window;
  WindowBalance b;
  const auto& cur = state.balance[static_cast<std::size_t>(Slot(state.balance_n - 1))];
  const auto& old = state.balance[static_cast<std::size_t>(Slot(state.balance_n - 1 - m))];
  b.residual = model.inertia_kg_m2 * (cur.w_B - old.w_B);
  for (long j = state.balance_n - m; j < state.balance_n; ++j) {
    const auto& s = state.balance[static_cast<std::size_t>(Slot(j))];
    b.residual -= s.dh_pred;
    b.span_s += s.dt_s;
    for (int g = 0; g < 6; ++g) b.group_h[static_cast<std::size_t>(g)] += s.group_h[static_cast<std::size_t>(g)];
  }
  for (double h : b.group_h) b.commanded += h;
  return b;
}

// The gyro axes whose reading has not changed at all over the balance's window (bit n: axis
// n): with the commands' momentum beyond the threshold on such an axis, the gyro is frozen.
// A working gyro's reading moves with any torque that large, noise or no noise.
unsigned FrozenGyroAxes(const FdirModel& model, const FdirState& state) {
  const int m = model.thruster_window;
  const auto& cur = state.balance[static_cast<std::size_t>(Slot(state.balance_n - 1))];
  unsigned frozen = 0b111;
  for (long j = state.balance_n - 1 - m; j < state.balance_n - 1 && frozen != 0; ++j) {
    const auto& s = state.balance[static_cast<std::size_t>(Slot(j))];
    for (int i = 0; i < 3; ++i) {
      if (s.w_B[i] != cur.w_B[i]) frozen &= ~(1U << i);
    }
  }
  return frozen;
}

// The open thrusters whose torque the unexplained one matches (within 25° and a factor of 2),
// nearest first, into state->candidates.
void StuckOnCandidates(const FdirModel& model, const Eigen::Vector3d& torque, FdirState* state) {
  state->n_candidates = 0;
  const dynamics::ThrusterSet& set = *model.thrusters;
  const double cos_limit = std::cos(DegToRad(25.0));
  for (int k = 0; k < set.size(); ++k) {
    if ((state->closed >> k & 1U) != 0) continue;
    const Eigen::Vector3d& tq = set.torque(k);
    const double n = tq.norm();
    if (!(n > 0.0) || torque.dot(tq) < cos_limit * n * torque.norm()) continue;
    const double ratio = torque.norm() / n;
    if (ratio < 0.5 || ratio > 2.0) continue;
    state->candidates[static_cast<std::size_t>(state->n_candidates++)] = k;
  }
  std::sort(state->candidates.begin(), state->candidates.begin() + state->n_candidates,
            [&](int a, int b) {
              return (set.torque(a) - torque).norm() < (set.torque(b) - torque).norm();
            });
}

// [N·m·s] The angular momentum the commanded pulses give, as the flight software believes them
// (its thrusters, the groups' effectiveness, none through a closed valve); each group's part
// along its axis added to `group_h`.
Eigen::Vector3d CommandedMomentum(const FdirModel& model, const FdirState& state,
                                  std::span<const dynamics::Pulse> commanded,
                                  std::array<double, 6>* group_h) {
  Eigen::Vector3d total = Eigen::Vector3d::Zero();
  for (const dynamics::Pulse& p : commanded) {
    const double on_s = p.end_s - p.start_s;
    if (!(on_s > 0.0) || (state.closed >> p.thruster & 1U) != 0) continue;
    const int g = model.group_of[static_cast<std::size_t>(p.thruster)];
    const double gain = g >= 0 ? state.group_gain[static_cast<std::size_t>(g)] : 1.0;
    const Eigen::Vector3d dh = model.thrusters->torque(p.thruster) * (on_s * gain);
    total += dh;
    if (g >= 0) (*group_h)[static_cast<std::size_t>(g)] += dh.dot(GroupAxis(g));
  }
  return total;
}

void StartValveTest(double t_s, FdirState* state) {
  const int k = state->candidates[static_cast<std::size_t>(state->testing)];
  state->closed |= 1U << k;
  state->test_start_s = t_s;
  state->flags |= kValveTest;
  RestartBalance(state);
}

// A torque missing from a commanded group: its believed effectiveness scaled down by what the
// balance says is missing. True when a group explains it.
bool Degrade(const FdirModel& model, const WindowBalance& b, FdirState* state) {
  int best = -1;
  double best_loss = 0.0;
  for (int g = 0; g < 6; ++g) {
    const double h = b.group_h[static_cast<std::size_t>(g)];
    if (!(h > 0.0)) continue;
    const double loss = -b.residual.dot(GroupAxis(g)) / h;  // fraction of its momentum missing
    if (loss > best_loss) {
      best_loss = loss;
      best = g;
    }
  }
  if (best < 0 || best_loss < 0.1) return false;
  const auto group = model.thrusters->group(best / 2, best % 2 == 0 ? 1 : -1);
  // Never below what one failed thruster leaves of the group ((n − 1)/n; half of a single
  // thruster's): a group is not given up on the balance's word. A belief below the truth
  // fires that sense too long and leaves the other sense to cancel it, and once a stuck
  // gyro's balance took a couple's gain to zero and the body spun up.
  const double n = static_cast<double>(group.size());
  const double floor = group.size() >= 2 ? (n - 1.0) / n : 0.5;
  double& gain = state->group_gain[static_cast<std::size_t>(best)];
  gain = std::max(floor, gain * (1.0 - std::min(best_loss, 1.0)));
  state->flags |= kGroupDegraded;
  if (group.size() == 1) {
    if (FdirEvent* e = LastEvent(state, Component::kThruster)) {
      e->index = group[0] + 1;
      e->isolated = true;
    }
  }
  return true;
}

void Decide(const FdirModel& model, double t_s, const WindowBalance& b, FdirState* state) {
  const Eigen::Vector3d torque = b.residual / b.span_s;
  // Most of the unexplained torque on gyro axes that read the same all window: the gyro.
  const unsigned frozen = FrozenGyroAxes(model, *state);
  if (frozen != 0) {
    double on_frozen_sq = 0.0;
    for (int i = 0; i < 3; ++i) {
      if ((frozen >> i & 1U) != 0) on_frozen_sq += torque[i] * torque[i];
    }
    if (on_frozen_sq >= 0.5 * torque.squaredNorm()) {
      ReplaceGyro(model, t_s, state);
      RestartBalance(state);
      return;
    }
  }
  AddEvent(state, Component::kThruster, t_s);
  StuckOnCandidates(model, torque, state);
  if (state->n_candidates > 0 && model.params.valves_closable) {
    state->testing = 0;
    state->test_residual = torque;
    StartValveTest(t_s, state);
    return;
  }
  if (state->n_candidates > 0) {  // it fires on: the balance counts it from now on
    const int k = state->candidates[0];
    state->known_torque_B += model.thrusters->torque(k);
    if (state->n_candidates == 1) {
      if (FdirEvent* e = LastEvent(state, Component::kThruster)) {
        e->index = k + 1;
        e->isolated = true;
      }
    }
  } else if (!Degrade(model, b, state)) {
    state->known_torque_B += torque;  // not explained: counted, so it is not found again
  }
  RestartBalance(state);
}

// The valve test's verdict once its balance covers a full window after the valve closed.
void EndValveTest(const FdirModel& model, double t_s, const WindowBalance& b, FdirState* state) {
  const int k = state->candidates[static_cast<std::size_t>(state->testing)];
  const Eigen::Vector3d torque = b.residual / b.span_s;
  if (torque.norm() < 0.5 * state->test_residual.norm()) {  // it went with the valve
    state->flags = static_cast<std::uint16_t>((state->flags & ~kValveTest) | kThrusterClosed);
    state->testing = -1;
    if (FdirEvent* e = LastEvent(state, Component::kThruster)) {
      e->index = k + 1;
      e->isolated = true;
    }
    RestartBalance(state);
    return;
  }
  state->closed &= ~(1U << k);
  if (++state->testing < state->n_candidates) {
    StartValveTest(t_s, state);
    return;
  }
  // No valve took it away: not a stuck-on thruster; a weak group, or left counted.
  state->testing = -1;
  state->flags = static_cast<std::uint16_t>(state->flags & ~kValveTest);
  if (!Degrade(model, b, state)) state->known_torque_B += state->test_residual;
  RestartBalance(state);
}

}  // namespace

void ValidateFdirParams(const FdirParams& params, double period_s, double gyro_period_s) {
  sim::CheckRanges(sim::Group::kFdir, &params, "fdir.");
  const auto window = [](const char* field, double span_s, double of_s, const char* what) {
    const int n = Cycles(span_s, of_s);
    if (n < 1 || n > kMaxFdirWindow) {
      throw ParameterError(fmt::format("fdir.{}", field), fmt::format("{}", span_s),
                           fmt::format("1 to {} {} of {} s", kMaxFdirWindow, what, of_s));
    }
  };
  window("gyro_window_s", params.gyro_window_s, period_s, "control cycles");
  window("sun_rate_window_s", params.sun_rate_window_s, period_s, "control cycles");
  window("thruster_window_s", params.thruster_window_s, gyro_period_s, "gyro samples");
  if (!(params.valve_test_s >= params.thruster_window_s + gyro_period_s)) {
    throw ParameterError("fdir.valve_test_s", fmt::format("{}", params.valve_test_s),
                         fmt::format("at least thruster_window_s + the gyro's sample period, {} s",
                                     params.thruster_window_s + gyro_period_s));
  }
}

void FdirModel::Derive() {
  ValidateFdirParams(params, period_s, gyro_period_s);
  thruster_window = Cycles(params.thruster_window_s, gyro_period_s);
  thruster_confirm = thruster_window + Cycles(params.thruster_confirm_s, gyro_period_s);
  gyro_window = Cycles(params.gyro_window_s, period_s);
  gyro_confirm = std::max(1, Cycles(params.gyro_confirm_s, period_s));
  sun_rate_window = Cycles(params.sun_rate_window_s, period_s);
  inertia_inv = inertia_kg_m2.inverse();
  if (sensor != nullptr) cos_alpha_gr = std::cos(sensor::AlphaGr(sensor->params().beta));
  group_of.fill(-1);
  if (thrusters == nullptr) return;
  for (int g = 0; g < 6; ++g) {
    for (int k : thrusters->group(g / 2, g % 2 == 0 ? 1 : -1))
      group_of[static_cast<std::size_t>(k)] = g;
  }
}

Eigen::Vector3d RateToUse(const FdirState& state, const Eigen::Vector3d& w_gyro_S) {
  if ((state.flags & kGyroReplaced) != 0) return state.sun_rate_S;
  if ((state.flags & kGyroCorrected) != 0) [[unlikely]] return w_gyro_S - state.gyro_bias_S;
  return w_gyro_S;
}

bool RateKnown(const FdirModel& model, const FdirState& state) {
  return (state.flags & kGyroReplaced) == 0 ||
         state.cycles - state.sun_rate_cycle <= 2L * model.sun_rate_window;
}

// The direction the lit faces' readings give alone, n_n · v = g_n solved for v (least squares
// with four): a common dimming scales v, not its direction. `otherwise` with fewer than three.
Eigen::Vector3d ScaleFreeDirection(const FdirModel& model, const sensor::Currents& currents,
                                   int excluded, const Eigen::Vector3d& otherwise) {
  estimation::SunEstimate unused;
  estimation::LitReadings r;
  if (!estimation::ReadCurrentsExcluding(currents, model.sensor->params().i_max, excluded,
                                         &unused, &r) ||
      r.count < 3)
    return otherwise;
  const Eigen::Vector3d v = estimation::LitFacesSolution(*model.sensor, r);
  return v.norm() > 0.0 ? Eigen::Vector3d(v.normalized()) : otherwise;
}

void MonitorSensors(const FdirModel& model, double t_s, const sensor::Currents& currents,
                    const estimation::SunEstimate& estimate, const Eigen::Vector3d& w_gyro_S,
                    FdirState* state) {
  if (!model.params.enabled) return;
  // The fixes come from an estimator that fits the model: the flight software's own when it
  // does (model, tracking), else the model's, here (the paper's and wls's errors of degrees
  // would put the track off the cells).
  estimation::SunEstimate own;
  if (!model.estimator_fits_model && model.isolator != nullptr)
    own = model.isolator->model().Estimate(currents, state->excluded_face);
  const estimation::SunEstimate& e = model.estimator_fits_model ? estimate : own;
  ++state->cycles;
  state->q = (state->q * Turn(RateToUse(*state, w_gyro_S), model.period_s)).normalized();
  FdirState::Fix& fix = state->fixes[static_cast<std::size_t>(Slot(state->cycles))];
  fix.q = state->q;
  fix.s_S = e.sun_S;
  // A fix: a unique estimate from three or more lit faces (the arc of one face, and the
  // ambiguities near the field's edge, lean on the gyro themselves), near the direction the
  // lit faces give alone. A penumbra dims every face alike, which the full-light model may
  // fit as a grazing Sun far from that direction (docs/faults.md, "False alarms").
  fix.valid = e.ok() && e.unique && !e.arc && e.lit >= 3 &&
              AngleBetween(e.sun_S, ScaleFreeDirection(model, currents, state->excluded_face,
                                                       e.sun_S)) <= model.params.fix_scale_free_rad;
  fix.lit = 0;
  const double lit_floor = model.params.gyro_fix_min_current * model.sensor->params().i_max;
  for (int n = 0; n < 4; ++n) {
    if (currents[static_cast<std::size_t>(n)] > lit_floor)
      fix.lit |= static_cast<std::uint8_t>(1U << n);
  }
  MonitorCells(model, t_s, currents, e, state);
  MonitorGyro(model, t_s, state);
}

void MonitorThrusters(const FdirModel& model, double t_s, bool sampled,
                      const Eigen::Vector3d& w_gyro_B, std::span<const dynamics::Pulse> commanded,
                      FdirState* state) {
  if (!model.params.enabled || model.thrusters == nullptr) return;
  const bool balance = (state->flags & kGyroReplaced) == 0;  // no balance without the gyro
  FdirState::Balance& pending = state->pending;
  if (balance && sampled) {
    pending.w_B = w_gyro_B;
    if (state->balance_n == 0) pending = {w_gyro_B, Eigen::Vector3d::Zero(), {}, 0.0};
    state->balance[static_cast<std::size_t>(Slot(state->balance_n++))] = pending;
    pending = {w_gyro_B, Eigen::Vector3d::Zero(), {}, 0.0};
    if (state->balance_n > model.thruster_window) {
      const WindowBalance b = Balance(model, *state);
      if (state->testing >= 0) {
        if (t_s - state->test_start_s >= model.params.valve_test_s - 1e-9)
          EndValveTest(model, t_s, b, state);
      } else {
        const double torque = b.residual.norm() / b.span_s;
        const double allowed = model.params.thruster_threshold_n_m +
                               model.params.thruster_relative * b.commanded / b.span_s;
        if (torque > allowed) {
          ++state->thruster_over;
          state->flags |= kThrusterSuspect;
        } else {
          state->thruster_over = 0;
          state->flags = static_cast<std::uint16_t>(state->flags & ~kThrusterSuspect);
        }
        // A gyro that disagrees with the Sun is blamed first: no thruster verdict meanwhile.
        if (state->thruster_over >= model.thruster_confirm &&
            (state->flags & kGyroSuspect) == 0) {
          Decide(model, t_s, b, state);
        }
      }
    }
  }
  // This cycle's commanded rate change, every cycle: the Sun-fix rates' window reaches back
  // to before the gyro was replaced.
  std::array<double, 6> unused{};
  const Eigen::Vector3d dh_cmd =
      CommandedMomentum(model, *state, commanded, balance ? &pending.group_h : &unused);
  state->dw_cmd_S[static_cast<std::size_t>(Slot(state->cycles))] =
      model.R_BS.transpose() * (model.inertia_inv * dh_cmd);
  if (!balance) return;
  // What this cycle's commands add before the next sample, with the gyroscopic torque and a
  // torque known to act (a stuck-on thruster that fires on).
  const Eigen::Vector3d h = model.inertia_kg_m2 * pending.w_B;
  pending.dh_pred += (state->known_torque_B - pending.w_B.cross(h)) * model.period_s;
  pending.dh_pred += dh_cmd;
  pending.dt_s += model.period_s;
}

std::string FdirStateText(std::uint16_t flags, int excluded_face, std::uint32_t closed,
                          int testing_thruster) {
  std::string out;
  const auto add = [&out](const std::string& part) {
    if (!out.empty()) out += '+';
    out += part;
  };
  if ((flags & kCellSuspect) != 0) add("cell_suspect");
  if ((flags & kCellExcluded) != 0) add(fmt::format("cell{}_excluded", excluded_face + 1));
  if ((flags & kThrusterSuspect) != 0) add("thruster_suspect");
  if ((flags & kValveTest) != 0) add(fmt::format("valve_test{}", testing_thruster + 1));
  if ((flags & kThrusterClosed) != 0) {
    for (int k = 0; k < 32; ++k) {
      if ((closed >> k & 1U) != 0 && k != testing_thruster)
        add(fmt::format("thruster{}_closed", k + 1));
    }
  }
  if ((flags & kGroupDegraded) != 0) add("group_degraded");
  if ((flags & kGyroSuspect) != 0) add("gyro_suspect");
  if ((flags & kGyroCorrected) != 0) add("gyro_corrected");
  if ((flags & kGyroReplaced) != 0) add("gyro_replaced");
  return out.empty() ? "ok" : out;
}

std::string DetectionLabels(std::span<const FdirEvent> events) {
  if (events.empty()) return "none";
  std::string out;
  for (const FdirEvent& e : events) {
    if (!out.empty()) out += ';';
    out += ComponentName(e.component);
    if (e.component != Component::kGyro) out += e.isolated ? fmt::format("{}", e.index) : "?";
    out += fmt::format("@{}", e.detected_s);
  }
  return out;
}

std::optional<std::vector<FdirEvent>> ParseDetectionLabels(std::string_view text) {
  std::vector<FdirEvent> out;
  if (text == "none") return out;
  for (bool more = true; more;) {
    const std::size_t end = std::min(text.find(';'), text.size());
    const std::string_view item = text.substr(0, end);
    more = end < text.size();  // a ';' follows: another item must
    text = more ? text.substr(end + 1) : std::string_view();
    const std::size_t at = item.find('@');
    if (at == std::string_view::npos) return std::nullopt;
    std::string_view name = item.substr(0, at);
    FdirEvent e;
    std::size_t digits = name.size();
    while (digits > 0 && (std::isdigit(static_cast<unsigned char>(name[digits - 1])) != 0 ||
                          name[digits - 1] == '?')) {
      --digits;
    }
    const auto component = ParseComponent(name.substr(0, digits));
    if (!component) return std::nullopt;
    e.component = *component;
    const std::string_view number = name.substr(digits);
    if (e.component == Component::kGyro) {
      if (!number.empty()) return std::nullopt;
      e.isolated = true;
    } else if (number != "?") {
      if (number.empty() || number.size() > 2 || number.find('?') != std::string_view::npos)
        return std::nullopt;
      e.index = std::stoi(std::string(number));
      if (e.index < 1) return std::nullopt;
      e.isolated = true;
    }
    const std::string t(item.substr(at + 1));
    char* stop = nullptr;
    e.detected_s = std::strtod(t.c_str(), &stop);
    if (t.empty() || stop != t.c_str() + t.size() || !std::isfinite(e.detected_s) ||
        e.detected_s < 0.0) {
      return std::nullopt;
    }
    out.push_back(e);
  }
  return out;
}

std::vector<FaultDetection> MatchDetections(std::span<const Fault> faults,
                                            std::span<const FdirEvent> events) {
  std::vector<FaultDetection> out;
  for (const Fault& f : faults) {
    FaultDetection d{f};
    for (const FdirEvent& e : events) {
      if (e.component != f.component || e.detected_s < f.start_s - 1e-9) continue;
      d.detected = true;
      d.detected_s = e.detected_s;
      d.isolated = e.isolated && (f.component == Component::kGyro || e.index == f.index);
      break;
    }
    out.push_back(d);
  }
  return out;
}

}  // namespace heliotrope::fault
