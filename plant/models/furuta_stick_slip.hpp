#pragma once
// The guards and events of a rotary pendulum's two stick–slip joints (furuta_joint_friction.hpp), shared
// by every model whose arm and pendulum joints carry a JointFriction: only how a model computes a stuck
// joint's holding torque differs (its actuator), so that is the one thing a model passes in.
//
// Guard layout: joint j (0 arm, 1 pendulum) owns guards 3j (its speed reaches zero while slipping),
// 3j + 1 and 3j + 2 (its holding torque reaches the forward / reverse break-away while stuck). Each guard
// is positive while nothing happens and falls through zero at its event; guards that do not apply in the
// current mode are held at a constant 1.
#include <array>
#include <cstddef>
#include <span>

#include "furuta_joint_friction.hpp"

namespace hilbench::furuta_stick_slip {

inline constexpr std::size_t kJoints = 2;
inline constexpr std::size_t kGuardsPerJoint = 3;
inline constexpr std::size_t kGuardCount = kJoints * kGuardsPerJoint;

using Frictions = std::array<JointFriction, kJoints>;
using SpeedStates = std::array<std::size_t, kJoints>;  // the state index of each joint's speed

// HoldingTorque: double(std::size_t joint, std::span<const double> x, std::span<const int> mode), the
// friction torque that would keep `joint` at rest in state x with the other joint in its mode.
template <class HoldingTorque>
void guards(const Frictions& friction, const SpeedStates& speed_state, std::span<const double> x, std::span<const int> mode,
            HoldingTorque holding, std::span<double> g) {
  for (std::size_t joint = 0; joint < kJoints; ++joint) {
    const std::size_t first = joint * kGuardsPerJoint;
    const double speed = x[speed_state[joint]];
    g[first] = mode[joint] == joint_forward ? speed : mode[joint] == joint_reverse ? -speed : 1.0;
    if (mode[joint] == joint_stuck) {
      const double h = holding(joint, x, mode);
      g[first + 1] = friction[joint].forward_break_margin(h);
      g[first + 2] = friction[joint].reverse_break_margin(h);
    } else {
      g[first + 1] = 1.0;
      g[first + 2] = 1.0;
    }
  }
}

// Applies guard `guard`'s event; false when it does not apply in the current mode.
template <class HoldingTorque>
bool on_event(const Frictions& friction, const SpeedStates& speed_state, std::size_t guard, std::span<double> x,
              std::span<int> mode, HoldingTorque holding) {
  if (guard >= kGuardCount) return false;
  const std::size_t joint = guard / kGuardsPerJoint;
  const std::size_t kind = guard % kGuardsPerJoint;
  if (kind == 0) {
    if (mode[joint] != joint_forward && mode[joint] != joint_reverse) return false;
    // Speed reached zero: at rest exactly, then stuck or slipping on whichever way holding demands.
    x[speed_state[joint]] = 0.0;
    mode[joint] = friction[joint].mode_at_rest(holding(joint, std::span<const double>(x), std::span<const int>(mode)));
    return true;
  }
  if (mode[joint] != joint_stuck) return false;
  mode[joint] = kind == 1 ? joint_forward : joint_reverse;
  return true;
}

// After the state was edited: a speed decides the slip direction; a joint put at rest is stuck until its
// break-away guard (checked before integrating on) says otherwise.
inline void modes_after_edit(const SpeedStates& speed_state, std::span<const double> x, std::span<int> mode) {
  for (std::size_t joint = 0; joint < kJoints; ++joint) {
    const double speed = x[speed_state[joint]];
    mode[joint] = speed > 0.0 ? joint_forward : speed < 0.0 ? joint_reverse : joint_stuck;
  }
}

}  // namespace hilbench::furuta_stick_slip
