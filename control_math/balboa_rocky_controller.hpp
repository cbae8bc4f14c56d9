#pragma once
// The report's balancing sketch (docs/reference/seed_002.md §5, §8.3-8.4), the part after the sensors:
// angle pre-processing with the del_theta drift filter, the 0.3 s start dwell, GetMotorAndAngle-
// Measurements, BalanceRocky with the final tuned gains, and the 0.78 rad shutoff. 32-bit float
// arithmetic as on the AVR, the sketch's constants as written (3.14159, fixed 0.01 s steps).
// Used on board by the balboa_text firmware emulation (server/devices) and, behind the host-side sensor
// integration of balboa_rocky_host.hpp, by hosts closing the same loop over the binary protocol.
#include <algorithm>
#include <cstdint>

namespace hilbench::controllers {

struct RockySensors {
  std::int32_t angle_mdeg = 0;      // Balance.cpp's `angle` (millidegrees, IMU frame)
  std::int32_t distance_left = 0;   // encoder counts since balanceResetEncoders()
  std::int32_t distance_right = 0;
  std::int16_t speed_left = 0;      // counts in the last update
  std::int16_t speed_right = 0;
};

// Defaults: the sketch's final tuned gains (§8.3), the report's base constants times its tuning factors.
struct RockyGains {
  float kp = 2001.8f / 1.5f;
  float ki = 9284.1f / 2.0f;
  float ci = -4.3075f / 2.0f;
  float jp = 4.268f * 5.0f;
  float ji = -87.8864f / 10.0f;
  float sync_gain = 1000.0f;

  // The report's 5-pole placement, Kp 2001.8, Ki 9284.1, Ci −4.3075, Jp 4.268, Ji −87.8864 (docs/reference/seed_002.md
  // §3.3: poles −α/3 ×3 and −0.1 ×2 for the left motor's α = 22.3146; the sketch's base constants before
  // its tuning factors), in the sign of the report's own design, Mfb = M/(1 + M·J): u = K(s)·θ − J(s)·v,
  // i.e. the sketch's sum v_d = Kp θ + Ki ∫θ + Jp v + Ji x + Ci ∫x with Jp, Ji, Ci negated. In the linear
  // model, sampled at 10 ms with a host's one-sample delay and the sketch's del_theta filter, that loop is
  // stable (slowest mode −0.045 /s, plus the marginal mode of where the robot comes to rest); the same
  // numbers added as the sketch writes them leave a mode at +0.31 /s, and the tuned gains one at
  // +0.62 /s (+0.32 without del_theta).
  static RockyGains five_pole_design() {
    RockyGains g;
    g.kp = 2001.8f;
    g.ki = 9284.1f;
    g.jp = -4.268f;
    g.ji = 87.8864f;
    g.ci = 4.3075f;
    return g;
  }
};

class RockyController {
 public:
  struct Step {
    bool armed_now = false;      // start_flag was set in this update: reset encoders, print "Starting"
    bool drive = false;          // BalanceRocky ran: apply left/right
    std::int16_t left = 0, right = 0;
  };

  // One pass of the timed block of loop(), after UpdateSensors(). `sensors` are read after any
  // balanceResetEncoders() this step asks for has been applied by the caller (see armed_now).
  Step update(const RockySensors& sensors) {
    Step s;
    angle_rad = static_cast<float>(sensors.angle_mdeg) / 1000.0f / 180.0f * 3.14159f - kFixedAngleCorrection - del_theta;
    if (angle_rad > 0.1f || angle_rad < -0.1f) start_counter = 0;
    if (angle_rad > -0.1f && angle_rad < 0.1f && !start_flag) {
      ++start_counter;
      if (start_counter > 30) {
        start_flag = true;
        s.armed_now = true;
      }
    }
    if (start_flag) {
      // The caller zeroes the encoder distances when armed_now (balanceResetEncoders), before this.
      const RockySensors& in = sensors;
      dist_left_m = static_cast<float>(s.armed_now ? 0 : in.distance_left) / kGearRatio / 12.0f * 80.0f / 1000.0f * 3.14159f;
      dist_right_m = static_cast<float>(s.armed_now ? 0 : in.distance_right) / kGearRatio / 12.0f * 80.0f / 1000.0f * 3.14159f;
      dist_accum += (dist_left_m + dist_right_m) * 0.01f / 2.0f;
      speed_left_m_s = static_cast<float>(in.speed_left) / kGearRatio / 12.0f * 80.0f / 1000.0f * 3.14159f * 100.0f;
      speed_right_m_s = static_cast<float>(in.speed_right) / kGearRatio / 12.0f * 80.0f / 1000.0f * 3.14159f * 100.0f;
      angle_rad_accum += angle_rad * 0.01f;
      del_theta = 0.999f * del_theta + 0.001f * angle_rad;
      balance(s);
    }
    return s;
  }

  // The shutoff check that runs on every loop() pass: true if it cut the motors now.
  bool check_shutoff() {
    if (start_flag && (angle_rad > 0.78f || angle_rad < -0.78f)) {
      start_flag = false;
      return true;
    }
    return false;
  }

  RockyGains gains;
  static constexpr float kFixedAngleCorrection = 0.262f;
  static constexpr float kGearRatio = 162.5f;
  // Sketch globals (the names of §8.3), readable for telemetry.
  float angle_rad = 0, angle_rad_accum = 0, del_theta = 0, dist_accum = 0;
  float dist_left_m = 0, dist_right_m = 0, speed_left_m_s = 0, speed_right_m_s = 0, speed_cont = 0;
  float des_speed_left = 0, des_speed_right = 0;
  int start_counter = 0;
  bool start_flag = false;

 private:
  void balance(Step& s) {
    const RockyGains& g = gains;
    const float avg_speed = (speed_left_m_s + speed_right_m_s) / 2.0f;
    const float avg_dist = (dist_left_m + dist_right_m) / 2.0f;
    const float v_d = g.kp * angle_rad + g.ki * angle_rad_accum + g.jp * avg_speed + g.ji * avg_dist + g.ci * dist_accum;
    float v_c_r = v_d + g.sync_gain * (dist_left_m - dist_right_m);
    float v_c_l = v_d + g.sync_gain * (dist_right_m - dist_left_m);
    des_speed_left = v_c_l;
    des_speed_right = v_c_r;
    v_c_l = std::clamp(v_c_l, -300.0f, 300.0f);
    v_c_r = std::clamp(v_c_r, -300.0f, 300.0f);
    s.drive = true;
    s.left = static_cast<std::int16_t>(v_c_l);
    s.right = static_cast<std::int16_t>(v_c_r);
  }
};

}  // namespace hilbench::controllers
