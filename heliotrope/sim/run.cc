#include "heliotrope/sim/run.h"

#include <algorithm>
#include <array>
#include <stdexcept>
#include <utility>

#include "heliotrope/math/angles.h"

namespace heliotrope::sim {

namespace {

// The Moon's and the Earth's caches; the central body's with the model's table.
std::array<environment::ReflectedLightCache, 2> AlbedoCaches(const SpacecraftModel& model) {
  const environment::Body central = environment::CentralBody(model.scenario.orbit);
  auto cache = [&](environment::Body body) {
    return environment::ReflectedLightCache(model.scenario.albedo.update_rad,
                                            body == central ? model.albedo_table : nullptr);
  };
  return {cache(environment::Body::kMoon), cache(environment::Body::kEarth)};
}

}  // namespace

RunState::RunState(const SpacecraftModel& model)
    : x{model.scenario.q_NB.normalized(), model.scenario.w_NB_B},
      rng(model.scenario.seed),
      albedo(AlbedoCaches(model)) {}

std::vector<const CycleStage*> SimulationRun::DefaultStages() {
  return {&SenseStage(), &EstimateStage(), &CommandStage(), &ActuateStage()};
}

SimulationRun::SimulationRun(std::shared_ptr<const SpacecraftModel> model,
                             std::function<void(const TraceRow&)> trace,
                             std::vector<const CycleStage*> stages)
    : model_(std::move(model)), stages_(std::move(stages)), state_(*model_) {
  if (std::find(stages_.begin(), stages_.end(), nullptr) != stages_.end())
    throw std::invalid_argument("SimulationRun: a null stage");
  if (model_->controller.pulse_capacity() > state_.pulses.size())
    throw std::length_error("SimulationRun: more thrusters than the pulse buffer holds");
  observers_ = {&statistics_, &modes_};
  if (trace) {
    trace_.emplace(std::move(trace));
    observers_.push_back(&*trace_);
  }
  observers_.push_back(&success_);
}

void SimulationRun::AddObserver(CycleObserver* observer) {
  if (observer == nullptr) throw std::invalid_argument("SimulationRun::AddObserver: null");
  observers_.push_back(observer);
}

bool SimulationRun::Step() {
  if (state_.ended) return false;
  const SpacecraftModel& model = *model_;
  Cycle cycle;
  cycle.t_ns = state_.t_ns;
  cycle.t_s = static_cast<double>(state_.t_ns) / 1e9;
  for (const CycleStage* stage : stages_) stage->Run(model, &state_, &cycle);
  bool stop = false;
  for (CycleObserver* observer : observers_) stop = observer->Observe(model, state_, cycle) || stop;
  if (stop || state_.t_ns + model.period_ns > model.limit_ns) {
    state_.ended = true;
    return false;
  }
  PropagateStage().Run(model, &state_, &cycle);
  if (state_.ended) return false;
  state_.t_ns += model.period_ns;
  return true;
}

RunResult SimulationRun::Result() {
  const SpacecraftModel& model = *model_;
  RunResult result;
  for (CycleObserver* observer : observers_) observer->Report(&result);
  if (!state_.failure.empty()) {
    // A run that diverged failed, whatever it reached before; its figures are the last
    // good state's.
    result.success = false;
    result.acquisition_time_s.reset();
    result.failure = state_.failure;
  }
  const dynamics::BodyState& x = state_.x;
  result.sim_time_s = static_cast<double>(state_.t_ns) / 1e9;
  result.fuel_kg = state_.tally.fuel_kg;
  result.pulses = state_.tally.pulses;
  result.impulse_n_s = state_.tally.impulse_n_s;
  result.max_albedo_current = state_.max_albedo_current;
  // The Sun where it is at the end (it moves with an environment).
  const Eigen::Vector3d sun_N =
      model.environment ? model.environment->At(result.sim_time_s).sun_N : model.sun_N;
  result.initial_sun_N = model.sun_N;
  result.final_pointing_err_rad =
      AngleBetween(x.q_NB.conjugate() * sun_N, model.controller.params().e_target_B);
  result.final_rate_rad_s = x.w_NB_B.cwiseAbs().maxCoeff();
  result.fdir_events.assign(state_.fdir.events.begin(),
                            state_.fdir.events.begin() + state_.fdir.n_events);
  return result;
}

}  // namespace heliotrope::sim
