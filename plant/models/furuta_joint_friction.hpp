#pragma once
// Viscous and Coulomb friction of one joint with stick–slip, switched by events rather than smoothed.
//
// Why events: the report's friction (seed 000 §1.7) is discontinuous at zero speed and has a real stuck
// state whose break-away level differs by direction. A tanh regularisation turns sticking into creep
// (the arm would keep sliding under any torque below break-away, so the report's 0.545 rad rest angle
// would drift) unless its slope is made so steep that CVODE needs tiny steps everywhere. With events the
// right-hand side is smooth inside each mode (the Coulomb torque is a constant picked by the slip
// direction), CVODE's root finder stops exactly where the joint's speed reaches zero or its holding
// torque reaches the break-away level, and a stuck joint is exactly at rest.
//
// Mode per joint: forward (+1) / reverse (−1) slipping, stuck (0), and `smooth` (2), which is never
// entered by simulation: Coulomb dropped and the viscous coefficient averaged over both directions,
// the smooth model the report linearises (§1.9) — operating points name it so linearisation is exact.
//
// Stick rule: a joint whose speed reaches zero stays stuck while the friction torque needed to hold it
// lies within [−r·T_forward, r·T_reverse] (r = static_ratio, 1 in the report). The holding torque is the
// constraint torque, motor/gravity plus what the other link's motion exerts through the coupling. The
// report's text uses the external torque alone to avoid computing constraint torques, but its own
// fixed-step simulation does not hold a joint either: its stuck branch only cancels the external torque,
// the coupling moves the joint off zero speed within a step, and the kinetic branch then chatters about
// zero — the Filippov sliding motion, which is exactly "stuck while the constraint torque is within the
// band". The two rules coincide when the coupling torque vanishes (a joint at rest with the other link
// at rest, the case the report argues from); the constraint form is the one that keeps a stuck mode
// consistent (no stuck joint being accelerated, no Zeno switching).
#include <algorithm>

namespace hilbench {

enum JointMode : int { joint_reverse = -1, joint_stuck = 0, joint_forward = 1, joint_smooth = 2 };

// T: double, or a seeded autodiff scalar for parameter sensitivities (autodiff_plant.hpp).
template <class T>
struct BasicJointFriction {
  T coulomb_forward = T(0.0);  // N m, opposing positive speed
  T coulomb_reverse = T(0.0);  // N m, opposing negative speed
  T viscous_forward = T(0.0);  // N m s/rad, for positive speed
  T viscous_reverse = T(0.0);  // N m s/rad, for negative speed
  T static_ratio = T(1.0);     // break-away level / kinetic level

  template <class S>
  [[nodiscard]] S torque(int mode, const S& speed) const {
    switch (mode) {
      case joint_forward: return -viscous_forward * speed - coulomb_forward;
      case joint_reverse: return -viscous_reverse * speed + coulomb_reverse;
      case joint_smooth: return -0.5 * (viscous_forward + viscous_reverse) * speed;
      default: return S(0.0);  // stuck: the holding torque is the constraint torque, not a term here
    }
  }

  // Guard margins while stuck: each falls through zero when holding needs more than static friction gives.
  template <class S>
  [[nodiscard]] S forward_break_margin(const S& holding) const { return holding + static_ratio * coulomb_forward; }
  template <class S>
  [[nodiscard]] S reverse_break_margin(const S& holding) const { return static_ratio * coulomb_reverse - holding; }

  // The mode a joint at zero speed takes given the friction torque that would hold it.
  [[nodiscard]] int mode_at_rest(double holding) const {
    if (forward_break_margin(holding) < 0.0) return joint_forward;
    if (reverse_break_margin(holding) < 0.0) return joint_reverse;
    return joint_stuck;
  }
};

using JointFriction = BasicJointFriction<double>;

}  // namespace hilbench
