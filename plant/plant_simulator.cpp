#include "plant_simulator.hpp"

#include <algorithm>
#include <stdexcept>

namespace hilbench {

PlantSimulator::PlantSimulator(std::unique_ptr<PlantModel> model, const IntegratorSettings& settings)
    : model_(std::move(model)),
      integrator_(make_integrator(*model_, settings)),
      x_(model_->state_specs().size(), 0.0),
      u_(model_->input_specs().size(), 0.0),
      d_(model_->disturbance_specs().size(), 0.0),
      mode_(model_->initial_mode()),
      event_counts_(model_->guard_specs().size(), 0) {
  reset();
}

void PlantSimulator::reset(double t0, std::span<const double> x0) {
  t_ = t0;
  std::fill(x_.begin(), x_.end(), 0.0);
  if (!x0.empty()) {
    if (x0.size() != x_.size()) throw std::invalid_argument("PlantSimulator::reset: wrong state size");
    std::copy(x0.begin(), x0.end(), x_.begin());
  }
  mode_ = model_->initial_mode();
  model_->on_state_edited(x_, mode_);
  std::fill(event_counts_.begin(), event_counts_.end(), 0);
  needs_restart_ = true;
}

void PlantSimulator::set_inputs(std::span<const double> u) {
  if (u.size() != u_.size()) throw std::invalid_argument("PlantSimulator::set_inputs: wrong input count");
  std::vector<double> conditioned(u.begin(), u.end());
  model_->condition_inputs(conditioned);
  if (conditioned != u_) {
    u_ = std::move(conditioned);
    needs_restart_ = true;
  }
}

void PlantSimulator::set_disturbances(std::span<const double> d) {
  if (d.size() != d_.size()) throw std::invalid_argument("PlantSimulator::set_disturbances: wrong count");
  scheduled_disturbance_.reset();
  if (!std::equal(d.begin(), d.end(), d_.begin())) {
    std::copy(d.begin(), d.end(), d_.begin());
    needs_restart_ = true;
  }
}

void PlantSimulator::edit_state(std::span<const double> x) {
  if (x.size() != x_.size()) throw std::invalid_argument("PlantSimulator::edit_state: wrong state size");
  std::copy(x.begin(), x.end(), x_.begin());
  model_->on_state_edited(x_, mode_);
  needs_restart_ = true;
}

void PlantSimulator::hold(std::size_t position_state, std::size_t velocity_state, double value) {
  hold_ = Hold{position_state, velocity_state, value};
  apply_hold();
}

void PlantSimulator::release() {
  hold_.reset();
  needs_restart_ = true;
}

void PlantSimulator::apply_hold() {
  x_[hold_->position] = hold_->value;
  x_[hold_->velocity] = 0.0;
  model_->on_state_edited(x_, mode_);
  needs_restart_ = true;
}

void PlantSimulator::parameters_changed() {
  model_->parameters_changed();
  model_->on_state_edited(x_, mode_);
  needs_restart_ = true;
}

void PlantSimulator::fire_pending_guards() {
  // A guard can only be found by the root finder if it crosses zero while integrating. An input,
  // disturbance or state change can put it past zero instantly (a push that lifts the pendulum off a
  // stopper); fire those events here, before integrating on.
  const auto specs = model_->guard_specs();
  if (specs.empty()) return;
  std::vector<double> g(specs.size());
  for (int round = 0; round < 8; ++round) {
    EvalContext ctx = context();
    model_->guards(ctx, x_, g);
    bool fired = false;
    for (std::size_t i = 0; i < specs.size() && !fired; ++i) {
      const bool past = (specs[i].direction < 0 && g[i] < 0.0) || (specs[i].direction > 0 && g[i] > 0.0);
      if (past && model_->on_event(i, ctx, x_, mode_)) {
        ++event_counts_[i];
        fired = true;
      }
    }
    if (!fired) return;
  }
}

void PlantSimulator::restart_integrator() {
  fire_pending_guards();
  held_ctx_ = context();
  integrator_->restart(t_, x_, held_ctx_);
  needs_restart_ = false;
}

void PlantSimulator::schedule_disturbances(double at, std::span<const double> d) {
  if (d.size() != d_.size()) throw std::invalid_argument("PlantSimulator::schedule_disturbances: wrong size");
  scheduled_disturbance_ = ScheduledDisturbance{std::max(at, t_), std::vector<double>(d.begin(), d.end())};
}

void PlantSimulator::advance_to(double t) {
  if (t < t_) throw std::invalid_argument("PlantSimulator::advance_to: time goes backwards");
  if (scheduled_disturbance_ && scheduled_disturbance_->at <= t) {
    integrate_to(scheduled_disturbance_->at);
    const std::vector<double> d = std::move(scheduled_disturbance_->d);
    set_disturbances(d);  // also clears the schedule
  }
  integrate_to(t);
}

void PlantSimulator::integrate_to(double t) {
  // A guard chattering forever (a Zeno bounce) must not hang the caller: bound the events per call.
  constexpr int kMaxEventsPerAdvance = 10000;
  int events = 0;
  while (t_ < t) {
    if (needs_restart_) restart_integrator();
    const AdvanceResult result = integrator_->advance(t, held_ctx_);
    t_ = result.t;
    const auto x = integrator_->state();
    std::copy(x.begin(), x.end(), x_.begin());
    if (!result.guard) {
      if (t_ < t) throw std::runtime_error("integrator stopped early without an event");
      break;
    }
    ++event_counts_[*result.guard];
    EvalContext ctx = context();
    if (model_->on_located_event(*result.guard, ctx, x_, mode_)) needs_restart_ = true;
    if (++events > kMaxEventsPerAdvance) throw std::runtime_error("too many events in one interval (Zeno behaviour)");
  }
  t_ = t;
  // Held: whatever the free dynamics did in between, the hand keeps the position where it is. Every
  // instant the MCU samples is an advance_to() end, so the sensor always sees the held angle.
  if (hold_) apply_hold();
}

std::vector<double> PlantSimulator::outputs() const {
  std::vector<double> y(model_->output_specs().size());
  model_->outputs(context(), x_, y);
  return y;
}

std::uint64_t PlantSimulator::event_count(const std::string& guard_name) const {
  const auto guards = model_->guard_specs();
  for (std::size_t i = 0; i < guards.size(); ++i) {
    if (guards[i].name == guard_name) return event_counts_[i];
  }
  return 0;
}

}  // namespace hilbench
