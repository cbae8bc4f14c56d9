#include "rk4_integrator.hpp"

#include <algorithm>
#include <cmath>

namespace hilbench {

Rk4Integrator::Rk4Integrator(const PlantModel& model, const IntegratorSettings& settings)
    : model_(model), h_(settings.rk4_step_s), n_(model.state_specs().size()) {
  for (auto* v : {&x_, &trial_, &k1_, &k2_, &k3_, &k4_, &tmp_}) v->assign(n_, 0.0);
  g_before_.assign(model.guard_specs().size(), 1.0);
  g_after_.assign(model.guard_specs().size(), 1.0);
}

void Rk4Integrator::restart(double t, std::span<const double> x, const EvalContext&) {
  std::copy(x.begin(), x.end(), x_.begin());
  t_ = t;
  ++stats_.restarts;
}

void Rk4Integrator::step(const EvalContext& base, double t, std::span<const double> x, double h, std::span<double> out) {
  EvalContext ctx = base;
  const auto eval = [&](double time, std::span<const double> at, std::vector<double>& k) {
    ctx.t = time;
    model_.derivatives(ctx, at, k);
    ++stats_.rhs_evaluations;
  };
  eval(t, x, k1_);
  for (std::size_t i = 0; i < n_; ++i) tmp_[i] = x[i] + 0.5 * h * k1_[i];
  eval(t + 0.5 * h, tmp_, k2_);
  for (std::size_t i = 0; i < n_; ++i) tmp_[i] = x[i] + 0.5 * h * k2_[i];
  eval(t + 0.5 * h, tmp_, k3_);
  for (std::size_t i = 0; i < n_; ++i) tmp_[i] = x[i] + h * k3_[i];
  eval(t + h, tmp_, k4_);
  for (std::size_t i = 0; i < n_; ++i) out[i] = x[i] + h / 6.0 * (k1_[i] + 2.0 * k2_[i] + 2.0 * k3_[i] + k4_[i]);
}

std::optional<std::size_t> Rk4Integrator::crossed(std::span<const double> before, std::span<const double> after) const {
  const auto guards = model_.guard_specs();
  for (std::size_t i = 0; i < guards.size(); ++i) {
    const bool falling = before[i] > 0.0 && after[i] <= 0.0;
    const bool rising = before[i] < 0.0 && after[i] >= 0.0;
    if ((guards[i].direction <= 0 && falling) || (guards[i].direction >= 0 && rising)) return i;
  }
  return std::nullopt;
}

AdvanceResult Rk4Integrator::advance(double t_end, const EvalContext& base) {
  EvalContext ctx = base;
  while (t_ < t_end) {
    // Land exactly on t_end rather than leaving a sliver step.
    const double h = (t_end - t_ <= h_ * (1.0 + 1e-9)) ? t_end - t_ : h_;
    step(ctx, t_, x_, h, trial_);
    ++stats_.steps;
    if (!g_before_.empty()) {
      ctx.t = t_;
      model_.guards(ctx, x_, g_before_);
      ctx.t = t_ + h;
      model_.guards(ctx, trial_, g_after_);
      if (const auto hit = crossed(g_before_, g_after_)) {
        // Bisect for the crossing time to 1e-10 s; report the state just after it.
        double lo = 0.0, hi = h;
        while (hi - lo > 1e-10) {
          const double mid = 0.5 * (lo + hi);
          step(ctx, t_, x_, mid, trial_);
          ctx.t = t_ + mid;
          model_.guards(ctx, trial_, g_after_);
          if (crossed(g_before_, g_after_)) {
            hi = mid;
          } else {
            lo = mid;
          }
        }
        step(ctx, t_, x_, hi, trial_);
        std::copy(trial_.begin(), trial_.end(), x_.begin());
        t_ += hi;
        return {t_, hit};
      }
    }
    std::copy(trial_.begin(), trial_.end(), x_.begin());
    t_ = (h == t_end - t_) ? t_end : t_ + h;
  }
  return {t_, std::nullopt};
}

}  // namespace hilbench
