#include "rk4_integrator.hpp"

#include <algorithm>
#include <cmath>

namespace hilbench {

Rk4Integrator::Rk4Integrator(const PlantModel& model, const IntegratorSettings& settings)
    : model_(model), h_(settings.rk4_step_s), n_(model.state_specs().size()) {
  for (auto* v : {&x_, &trial_, &k1_, &k2_, &k3_, &k4_, &tmp_, &x_departure_, &ahead_x0_, &ahead_x1_, &ahead_k1_,
                  &ahead_k2_, &ahead_k3_, &ahead_k4_}) {
    v->assign(n_, 0.0);
  }
  g_before_.assign(model.guard_specs().size(), 1.0);
  g_departure_.assign(model.guard_specs().size(), 1.0);
  g_after_.assign(model.guard_specs().size(), 1.0);
}

void Rk4Integrator::restart(double t, std::span<const double> x, const EvalContext&) {
  std::copy(x.begin(), x.end(), x_.begin());
  t_ = t;
  ahead_ = false;
  ++stats_.restarts;
}

void Rk4Integrator::interpolate(double t) {
  // The continuous extension of classical RK4 (third order; Hairer, Nørsett, Wanner, Solving ODEs I,
  // II.6): x(t0 + θh) = x0 + h (b1 k1 + b2 k2 + b3 k3 + b4 k4), which is the step itself at θ = 1.
  const double th = (t - ahead_t0_) / h_;
  const double b1 = th * (1.0 - th * (1.5 - th * (2.0 / 3.0)));
  const double b23 = th * th * (1.0 - th * (2.0 / 3.0));
  const double b4 = th * th * (-0.5 + th * (2.0 / 3.0));
  for (std::size_t i = 0; i < n_; ++i) {
    x_[i] = ahead_x0_[i] + h_ * (b1 * ahead_k1_[i] + b23 * (ahead_k2_[i] + ahead_k3_[i]) + b4 * ahead_k4_[i]);
  }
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

void Rk4Integrator::departure_values(const EvalContext& base, std::span<double> g) {
  // A guard exactly at zero where a step starts (an event just put the state on it: the pendulum at the
  // stopper angle after a bounce, a joint's speed set to zero) takes the sign it moves to, as CVODE's and
  // ARKODE's root finders do (their first check of a step just after a restart): a stopper left by a
  // rebound counts when the pendulum comes back, and a guard that moves straight to its event side is no
  // crossing. Taking the zero itself as "before" would miss a rebound too slow to leave the stopper for a
  // whole step, and every later step would start past the stopper (measured: the AeroShield through its
  // 210° stopper at 1 ms steps and a 100 Hz host).
  bool any_zero = false;
  for (const double v : g) any_zero = any_zero || v == 0.0;
  if (!any_zero) return;
  constexpr double kDeparture = 1e-10;  // s, the resolution the crossing is bisected to
  EvalContext ctx = base;
  step(ctx, t_, x_, kDeparture, x_departure_);
  ctx.t = t_ + kDeparture;
  model_.guards(ctx, x_departure_, g_departure_);
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (g[i] == 0.0) g[i] = g_departure_[i];
  }
}

AdvanceResult Rk4Integrator::advance(double t_end, const EvalContext& base) {
  EvalContext ctx = base;
  if (ahead_) {
    // The last call ended inside a step taken ahead: report from it while t_end is still inside, then
    // continue from its end.
    const double step_end = ahead_t0_ + h_;
    if (t_end < step_end - h_ * 1e-9) {
      interpolate(t_end);
      t_ = t_end;
      return {t_, std::nullopt};
    }
    std::copy(ahead_x1_.begin(), ahead_x1_.end(), x_.begin());
    t_ = t_end <= step_end + h_ * 1e-9 ? t_end : step_end;
    ahead_ = false;
  }
  while (t_ < t_end) {
    // A whole step where one fits; exactly onto t_end when it is within rounding of a step away. When
    // t_end falls inside the next step, that step is taken whole and t_end's state interpolated from it
    // (third order, interpolate()), so that the step grid runs on through instants where the host only
    // samples, instead of being cut at each: no step is spent on the sliver up to t_end (the 60 s,
    // 100 Hz PID scenario: 51551 steps instead of 57205). A restart at t_end (a new input) discards the
    // step taken ahead and starts from the interpolated state (its error, O(h^4) per restart, is far
    // below the method's own: under 7e-10 against the exact solution in ReportsTheStateBetweenStepsAndRestarts-
    // FromIt). A guard crossing within the step taken ahead cuts the step at t_end instead, as before.
    const double remaining = t_end - t_;
    bool ahead = remaining < h_ * (1.0 - 1e-9);
    double h = ahead || remaining > h_ * (1.0 + 1e-9) ? h_ : remaining;
    step(ctx, t_, x_, h, trial_);
    ++stats_.steps;
    if (ahead) {
      for (auto [from, to] : {std::pair{&k1_, &ahead_k1_}, {&k2_, &ahead_k2_}, {&k3_, &ahead_k3_}, {&k4_, &ahead_k4_}}) {
        std::copy(from->begin(), from->end(), to->begin());
      }
    }
    if (!g_before_.empty()) {
      ctx.t = t_;
      model_.guards(ctx, x_, g_before_);
      departure_values(ctx, g_before_);
      ctx.t = t_ + h;
      model_.guards(ctx, trial_, g_after_);
      if (ahead && crossed(g_before_, g_after_)) {
        ahead = false;
        h = remaining;
        step(ctx, t_, x_, h, trial_);
        ++stats_.steps;
        ctx.t = t_ + h;
        model_.guards(ctx, trial_, g_after_);
      }
      if (crossed(g_before_, g_after_)) {
        // Bisect for the first crossing time to 1e-10 s; report the state just after it, and the guard that
        // crossed there: when several cross within one step (a Furuta arm and pendulum stopping within
        // the same millisecond), the one found over the whole step is not necessarily the first.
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
        ctx.t = t_ + hi;
        model_.guards(ctx, trial_, g_after_);
        const auto hit = crossed(g_before_, g_after_);
        std::copy(trial_.begin(), trial_.end(), x_.begin());
        t_ += hi;
        return {t_, hit};
      }
    }
    if (ahead) {
      ahead_ = true;
      ahead_t0_ = t_;
      std::copy(x_.begin(), x_.end(), ahead_x0_.begin());
      std::copy(trial_.begin(), trial_.end(), ahead_x1_.begin());
      interpolate(t_end);
      t_ = t_end;
      break;
    }
    std::copy(trial_.begin(), trial_.end(), x_.begin());
    t_ = (h == t_end - t_) ? t_end : t_ + h;
  }
  return {t_, std::nullopt};
}

}  // namespace hilbench
