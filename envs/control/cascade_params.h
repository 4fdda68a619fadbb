// PX4 parameters of the multicopter cascade, with PX4's names and v1.14 defaults, plus the loop
// rates and the PX4 release modelled. Units are PX4's (angles in degrees in the parameter, radians
// inside the laws).
#pragma once

#include <string>
#include <vector>

#include "common/params.h"

namespace airpilot::control {

// The PX4 release the cascade models, the one place it is named. "1.14" (v1.14, the default):
// every loop as in that release. "main" (PX4 main, 2025): adds the yaw-torque low-pass
// MC_YAW_TQ_CUTOFF and makes MPC_ACC_DECOUPLE = 0 (tilt from the vertical acceleration too)
// available. Both low-pass the rate loop's D-term input with a first-order filter (v1.13+).
enum class Px4Version { kV1_14, kMain };

struct CascadeParams {
  std::string px4_version = "1.14";  // "1.14" | "main"
  Px4Version Px4VersionKind() const {
    return px4_version == "main" ? Px4Version::kMain : Px4Version::kV1_14;
  }

  // Loop rates (Hz). Each must divide the physics rate; the agent rate lives in the task.
  double rate_loop_hz = 500.0;
  double attitude_loop_hz = 500.0;
  double position_loop_hz = 100.0;

  // Position P (mc_pos_control).
  double MPC_XY_P = 0.95;
  double MPC_Z_P = 1.0;
  double MPC_XY_VEL_MAX = 12.0;   // m/s
  double MPC_Z_VEL_MAX_UP = 3.0;  // m/s
  double MPC_Z_VEL_MAX_DN = 1.5;  // m/s

  // Velocity PID.
  double MPC_XY_VEL_P_ACC = 1.8;
  double MPC_XY_VEL_I_ACC = 0.4;
  double MPC_XY_VEL_D_ACC = 0.2;
  double MPC_Z_VEL_P_ACC = 4.0;
  double MPC_Z_VEL_I_ACC = 2.0;
  double MPC_Z_VEL_D_ACC = 0.0;
  double MPC_VELD_LP = 5.0;  // Hz, low-pass on the velocity derivative

  // Acceleration to thrust and attitude.
  double MPC_TILTMAX_AIR = 45.0;  // deg
  double MPC_THR_HOVER = 0.5;     // normalised collective thrust at hover
  bool MPC_USE_HTE = true;  // hover-thrust estimator: ideal, uses the model's true hover thrust
  double MPC_THR_MIN = 0.12;
  double MPC_THR_MAX = 1.0;
  double MPC_THR_XY_MARG = 0.3;
  double MPC_ACC_HOR_MAX = 5.0;  // m/s^2
  int MPC_ACC_DECOUPLE = 1;      // PX4 main only; v1.14 always decouples (as 1)

  // Attitude P (mc_att_control).
  double MC_ROLL_P = 6.5;
  double MC_PITCH_P = 6.5;
  double MC_YAW_P = 2.8;
  double MC_YAW_WEIGHT = 0.4;
  double MC_ROLLRATE_MAX = 220.0;   // deg/s
  double MC_PITCHRATE_MAX = 220.0;  // deg/s
  double MC_YAWRATE_MAX = 200.0;    // deg/s

  // Rate PID (rate_control).
  double MC_ROLLRATE_P = 0.15, MC_ROLLRATE_I = 0.2, MC_ROLLRATE_D = 0.003, MC_ROLLRATE_FF = 0.0;
  double MC_ROLLRATE_K = 1.0, MC_RR_INT_LIM = 0.3;
  double MC_PITCHRATE_P = 0.15, MC_PITCHRATE_I = 0.2, MC_PITCHRATE_D = 0.003, MC_PITCHRATE_FF = 0.0;
  double MC_PITCHRATE_K = 1.0, MC_PR_INT_LIM = 0.3;
  double MC_YAWRATE_P = 0.2, MC_YAWRATE_I = 0.1, MC_YAWRATE_D = 0.0, MC_YAWRATE_FF = 0.0;
  double MC_YAWRATE_K = 1.0, MC_YR_INT_LIM = 0.3;
  double MC_YAW_TQ_CUTOFF = 2.0;   // Hz, low-pass on the yaw torque (PX4 main only)
  double IMU_DGYRO_CUTOFF = 30.0;  // Hz, first-order low-pass on the angular acceleration (D term)

  // Control allocation (quad X, PX4 rotor model).
  double CA_ROTOR_CT = 6.5;   // thrust coefficient of every rotor
  double CA_ROTOR_KM = 0.05;  // moment coefficient magnitude; the sign comes from the spin

  void Describe(ParamList& p);
  std::vector<ParamError> Validate(double physics_rate_hz) const;
};

}  // namespace airpilot::control
