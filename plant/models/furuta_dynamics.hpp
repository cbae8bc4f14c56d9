#pragma once
// Rigid two-link rotary (Furuta) pendulum, in the conventions of seed 000 (docs/reference/seed_000.md §1.2–1.6):
// arm angle θ about the vertical motor axis, pendulum angle α about the arm, α = 0 upright, α = π hanging.
//
//   M(α) [θ̈ α̈]ᵀ + h(α, θ̇, α̇) = [Q_θ Q_α]ᵀ
//   M11 = J_arm + m2 l1² + C2 sin²α + I2xx cos²α,   M12 = C3 cos α,   M22 = C1
//   h1  = 2 (C2 − I2xx) θ̇ α̇ sin α cos α − C3 α̇² sin α
//   h2  = −(C2 − I2xx) θ̇² sin α cos α − C4 sin α
//   C1 = I2zz + m2 l2c²,  C2 = I2yy + m2 l2c²,  C3 = m2 l1 l2c − I2xz,  C4 = m2 g l2c
//
// Q holds every generalised non-conservative torque (motor, viscous, Coulomb, external). Any Furuta model
// (other seeds, other actuators) reuses this and only adds its actuator and friction; a model written with
// α = 0 hanging maps its angle before calling. Templated so AutoDiff scalars flow through.
#include <cmath>

namespace hilbench {

// T: double, or a seeded autodiff scalar for parameter sensitivities (autodiff_plant.hpp).
template <class T>
struct BasicFurutaInertia {
  T arm_inertia = T(0.0);  // arm and rotor about the motor axis (seed 000's I1zt)
  T pendulum_mass = T(0.0);
  T arm_length = T(0.0);   // motor axis to the pendulum's plane (l1)
  T pendulum_com = T(0.0); // pendulum pivot to its centre of mass (l2c)
  T i2xx = T(0.0), i2yy = T(0.0), i2zz = T(0.0), i2xz = T(0.0);  // pendulum about its COM, report frame
  T gravity = T(9.81);

  [[nodiscard]] T c1() const { return i2zz + pendulum_mass * pendulum_com * pendulum_com; }
  [[nodiscard]] T c2() const { return i2yy + pendulum_mass * pendulum_com * pendulum_com; }
  [[nodiscard]] T c3() const { return pendulum_mass * arm_length * pendulum_com - i2xz; }
  [[nodiscard]] T c4() const { return pendulum_mass * gravity * pendulum_com; }
  // C5 = the arm-axis inertia with the pendulum upright (M11 at α = 0).
  [[nodiscard]] T c5() const { return arm_inertia + i2xx + pendulum_mass * arm_length * arm_length; }
};
using FurutaInertia = BasicFurutaInertia<double>;

template <class S>
struct FurutaTerms {
  S m11, m12, m22;  // mass matrix (symmetric)
  S h1, h2;         // Coriolis, centrifugal and gravity terms, on the left-hand side
};

template <class S, class T>
FurutaTerms<S> furuta_terms(const BasicFurutaInertia<T>& p, const S& alpha, const S& theta_dot, const S& alpha_dot) {
  using std::cos;
  using std::sin;
  const S s = sin(alpha);
  const S c = cos(alpha);
  const T c2_minus_ixx = p.c2() - p.i2xx;
  FurutaTerms<S> t;
  t.m11 = p.arm_inertia + p.pendulum_mass * p.arm_length * p.arm_length + p.c2() * s * s + p.i2xx * c * c;
  t.m12 = p.c3() * c;
  t.m22 = S(p.c1());
  t.h1 = 2.0 * c2_minus_ixx * theta_dot * alpha_dot * s * c - p.c3() * alpha_dot * alpha_dot * s;
  t.h2 = -c2_minus_ixx * theta_dot * theta_dot * s * c - p.c4() * s;
  return t;
}

// Accelerations with some joints held at rest by static friction: a stuck joint's acceleration is zero
// and its friction supplies whatever torque that takes (the constraint torque, see holding_torque()).
template <class S>
void furuta_accelerations(const FurutaTerms<S>& t, const S& q1, const S& q2, bool arm_stuck, bool pendulum_stuck,
                          S& theta_ddot, S& alpha_ddot) {
  const S r1 = q1 - t.h1;
  const S r2 = q2 - t.h2;
  if (arm_stuck && pendulum_stuck) {
    theta_ddot = S(0.0);
    alpha_ddot = S(0.0);
  } else if (arm_stuck) {
    theta_ddot = S(0.0);
    alpha_ddot = r2 / t.m22;
  } else if (pendulum_stuck) {
    theta_ddot = r1 / t.m11;
    alpha_ddot = S(0.0);
  } else {
    const S det = t.m11 * t.m22 - t.m12 * t.m12;  // > 0: M is positive definite
    theta_ddot = (t.m22 * r1 - t.m12 * r2) / det;
    alpha_ddot = (t.m11 * r2 - t.m12 * r1) / det;
  }
}

// The friction torque a stuck joint must supply to keep it at rest, from its own row of the equations
// with the accelerations above: M_j q̈ + h_j = Q_j + τ_f.
template <class S>
S holding_torque(const FurutaTerms<S>& t, bool arm, const S& q_without_coulomb, const S& theta_ddot, const S& alpha_ddot) {
  if (arm) return t.m11 * theta_ddot + t.m12 * alpha_ddot + t.h1 - q_without_coulomb;
  return t.m12 * theta_ddot + t.m22 * alpha_ddot + t.h2 - q_without_coulomb;
}

}  // namespace hilbench
