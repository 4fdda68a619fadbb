// PositionControl: position setpoint (m, NED; NaN = none) + velocity feed-forward (m/s, NED) +
// position estimate -> velocity setpoint (m/s, NED), limited as PX4's PositionControl does.
#pragma once

#include <Eigen/Core>

#include "envs/control/cascade_params.h"

namespace airpilot::control {

// Constrains v0 + v1 to norm <= max, keeping as much of v0 (the priority part) as it can
// (PX4 ControlMath::constrainXY).
Eigen::Vector2d ConstrainXY(const Eigen::Vector2d& v0, const Eigen::Vector2d& v1, double max);

class PositionControl {
 public:
  explicit PositionControl(const CascadeParams& params);

  // Forgets the previous velocity setpoint (the MPC_ACC_HOR_MAX slew restarts from the
  // measured velocity).
  void Reset();

  // vel_sp = vel_ff + Kp (pos_sp - pos), per axis; a non-finite position setpoint or estimate
  // makes that axis's P term add nothing (PX4's offboard velocity mode). Horizontal norm limited
  // to MPC_XY_VEL_MAX with the position part kept ahead of the feed-forward; vertical clamped to
  // [-MPC_Z_VEL_MAX_UP, MPC_Z_VEL_MAX_DN]. In position mode (all of pos_sp finite), the
  // horizontal setpoint may change by at most MPC_ACC_HOR_MAX * dt per call: PX4 shapes position-
  // mode setpoints with that acceleration in its flight task, and passes offboard velocities as
  // they are. velocity (m/s, NED) only seeds that slew. dt (s) is the position-loop period.
  Eigen::Vector3d Update(const Eigen::Vector3d& position_sp, const Eigen::Vector3d& velocity_ff,
                         const Eigen::Vector3d& position, const Eigen::Vector3d& velocity,
                         double dt);

  // Every member, for checkpoints (common/binary_io.h Field): list each member added.
  template <typename Self, typename Visit>
  static void Fields(Self& s, Visit&& visit) {
    visit(s.gain_p_, s.vel_max_xy_, s.vel_max_up_, s.vel_max_dn_, s.acc_max_xy_, s.last_vel_sp_xy_,
          s.has_last_);
  }

 private:
  Eigen::Vector3d gain_p_;
  double vel_max_xy_;
  double vel_max_up_;
  double vel_max_dn_;
  double acc_max_xy_;  // m/s^2, 0 = no slew

  Eigen::Vector2d last_vel_sp_xy_ = Eigen::Vector2d::Zero();
  bool has_last_ = false;
};

}  // namespace airpilot::control
