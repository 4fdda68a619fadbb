#include "envs/control/cascade_params.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace airpilot::control {

void CascadeParams::Describe(ParamList& p) {
  // Ranges are the physically sensible ones (wider than PX4's ground-station ranges so that
  // sweeps and learned gains may leave them); cross-field rules live in Validate().
  p.AddChoice("px4_version", px4_version, {"1.14", "main"},
              "PX4 release modelled: 1.14 (every loop as v1.14) or main (adds MC_YAW_TQ_CUTOFF "
              "and MPC_ACC_DECOUPLE = 0)");
  p.Add("rate_loop_hz", rate_loop_hz, "Hz", 1.0, 1e5,
        "Rate loop (rate PID + allocation) frequency; must divide the physics rate");
  p.Add("attitude_loop_hz", attitude_loop_hz, "Hz", 1.0, 1e5,
        "Attitude loop frequency; must divide the physics rate, <= rate_loop_hz");
  p.Add("position_loop_hz", position_loop_hz, "Hz", 1.0, 1e5,
        "Position/velocity loop frequency; must divide the physics rate, <= attitude_loop_hz");

  p.Add("MPC_XY_P", MPC_XY_P, "1/s", 0.0, 100.0, "Horizontal position P gain");
  p.Add("MPC_Z_P", MPC_Z_P, "1/s", 0.0, 100.0, "Vertical position P gain");
  p.Add("MPC_XY_VEL_MAX", MPC_XY_VEL_MAX, "m/s", 0.01, 100.0,
        "Maximum horizontal velocity setpoint");
  p.Add("MPC_Z_VEL_MAX_UP", MPC_Z_VEL_MAX_UP, "m/s", 0.01, 100.0,
        "Maximum ascent velocity setpoint");
  p.Add("MPC_Z_VEL_MAX_DN", MPC_Z_VEL_MAX_DN, "m/s", 0.01, 100.0,
        "Maximum descent velocity setpoint");

  p.Add("MPC_XY_VEL_P_ACC", MPC_XY_VEL_P_ACC, "1/s", 1e-3, 100.0,
        "Horizontal velocity P gain (acceleration per velocity error); > 0 for anti-windup");
  p.Add("MPC_XY_VEL_I_ACC", MPC_XY_VEL_I_ACC, "1/s^2", 0.0, 100.0, "Horizontal velocity I gain");
  p.Add("MPC_XY_VEL_D_ACC", MPC_XY_VEL_D_ACC, "", 0.0, 100.0,
        "Horizontal velocity D gain on the measured velocity derivative");
  p.Add("MPC_Z_VEL_P_ACC", MPC_Z_VEL_P_ACC, "1/s", 0.0, 100.0, "Vertical velocity P gain");
  p.Add("MPC_Z_VEL_I_ACC", MPC_Z_VEL_I_ACC, "1/s^2", 0.0, 100.0, "Vertical velocity I gain");
  p.Add("MPC_Z_VEL_D_ACC", MPC_Z_VEL_D_ACC, "", 0.0, 100.0,
        "Vertical velocity D gain on the measured velocity derivative");
  p.Add("MPC_VELD_LP", MPC_VELD_LP, "Hz", 1e-3, 1e4,
        "Low-pass cutoff of the velocity derivative (D term); below the position loop's Nyquist");

  p.Add("MPC_TILTMAX_AIR", MPC_TILTMAX_AIR, "deg", 1e-3, 90.0,
        "Maximum tilt of the thrust vector in flight");
  p.Add("MPC_THR_HOVER", MPC_THR_HOVER, "", 0.0, 1.0,
        "Normalised collective thrust at hover (replaced by the estimator when MPC_USE_HTE)");
  p.Add("MPC_USE_HTE", MPC_USE_HTE,
        "Use the hover-thrust estimator (here ideal: the env passes the model's hover thrust)");
  p.Add("MPC_THR_MIN", MPC_THR_MIN, "", 0.0, 1.0, "Minimum collective thrust in flight");
  p.Add("MPC_THR_MAX", MPC_THR_MAX, "", 0.0, 1.0, "Maximum collective thrust");
  p.Add("MPC_THR_XY_MARG", MPC_THR_XY_MARG, "", 0.0, 1.0,
        "Horizontal thrust kept when the vertical thrust saturates (vertical priority)");
  p.Add("MPC_ACC_HOR_MAX", MPC_ACC_HOR_MAX, "m/s^2", 0.0, 100.0,
        "Max rate of change of the horizontal velocity setpoint in position mode; 0 = off");
  p.Add("MPC_ACC_DECOUPLE", MPC_ACC_DECOUPLE, "", 0, 1,
        "1: tilt from horizontal acceleration only; 0: include the vertical acceleration "
        "(px4_version = main only; v1.14 always behaves as 1)");

  p.Add("MC_ROLL_P", MC_ROLL_P, "1/s", 0.0, 100.0, "Roll attitude P gain");
  p.Add("MC_PITCH_P", MC_PITCH_P, "1/s", 0.0, 100.0, "Pitch attitude P gain");
  p.Add("MC_YAW_P", MC_YAW_P, "1/s", 0.0, 100.0, "Yaw attitude P gain");
  p.Add("MC_YAW_WEIGHT", MC_YAW_WEIGHT, "", 0.0, 1.0,
        "Weight of yaw against roll/pitch in the attitude error (yaw gain is divided by it)");
  p.Add("MC_ROLLRATE_MAX", MC_ROLLRATE_MAX, "deg/s", 1e-3, 3600.0, "Maximum roll rate setpoint");
  p.Add("MC_PITCHRATE_MAX", MC_PITCHRATE_MAX, "deg/s", 1e-3, 3600.0, "Maximum pitch rate setpoint");
  p.Add("MC_YAWRATE_MAX", MC_YAWRATE_MAX, "deg/s", 1e-3, 3600.0, "Maximum yaw rate setpoint");

  p.Add("MC_ROLLRATE_P", MC_ROLLRATE_P, "s", 0.0, 10.0, "Roll rate P gain (torque per rad/s)");
  p.Add("MC_ROLLRATE_I", MC_ROLLRATE_I, "", 0.0, 100.0, "Roll rate I gain");
  p.Add("MC_ROLLRATE_D", MC_ROLLRATE_D, "s^2", 0.0, 10.0,
        "Roll rate D gain on the filtered angular acceleration");
  p.Add("MC_ROLLRATE_FF", MC_ROLLRATE_FF, "s", 0.0, 10.0, "Roll rate feed-forward gain");
  p.Add("MC_ROLLRATE_K", MC_ROLLRATE_K, "", 0.0, 100.0,
        "Roll rate controller gain (scales P, I, D)");
  p.Add("MC_RR_INT_LIM", MC_RR_INT_LIM, "", 0.0, 10.0, "Roll rate integrator limit (torque)");
  p.Add("MC_PITCHRATE_P", MC_PITCHRATE_P, "s", 0.0, 10.0, "Pitch rate P gain");
  p.Add("MC_PITCHRATE_I", MC_PITCHRATE_I, "", 0.0, 100.0, "Pitch rate I gain");
  p.Add("MC_PITCHRATE_D", MC_PITCHRATE_D, "s^2", 0.0, 10.0, "Pitch rate D gain");
  p.Add("MC_PITCHRATE_FF", MC_PITCHRATE_FF, "s", 0.0, 10.0, "Pitch rate feed-forward gain");
  p.Add("MC_PITCHRATE_K", MC_PITCHRATE_K, "", 0.0, 100.0,
        "Pitch rate controller gain (scales P, I, D)");
  p.Add("MC_PR_INT_LIM", MC_PR_INT_LIM, "", 0.0, 10.0, "Pitch rate integrator limit (torque)");
  p.Add("MC_YAWRATE_P", MC_YAWRATE_P, "s", 0.0, 10.0, "Yaw rate P gain");
  p.Add("MC_YAWRATE_I", MC_YAWRATE_I, "", 0.0, 100.0, "Yaw rate I gain");
  p.Add("MC_YAWRATE_D", MC_YAWRATE_D, "s^2", 0.0, 10.0, "Yaw rate D gain");
  p.Add("MC_YAWRATE_FF", MC_YAWRATE_FF, "s", 0.0, 10.0, "Yaw rate feed-forward gain");
  p.Add("MC_YAWRATE_K", MC_YAWRATE_K, "", 0.0, 100.0, "Yaw rate controller gain (scales P, I, D)");
  p.Add("MC_YR_INT_LIM", MC_YR_INT_LIM, "", 0.0, 10.0, "Yaw rate integrator limit (torque)");
  p.Add("MC_YAW_TQ_CUTOFF", MC_YAW_TQ_CUTOFF, "Hz", 1e-3, 1e4,
        "Low-pass cutoff of the yaw torque setpoint (px4_version = main only; v1.14 has no such "
        "filter); below the rate loop's Nyquist");
  p.Add(
      "IMU_DGYRO_CUTOFF", IMU_DGYRO_CUTOFF, "Hz", 1e-3, 1e4,
      "First-order low-pass cutoff of the angular acceleration (rate D term, v1.13+ AlphaFilter); "
      "below the rate loop's Nyquist");

  p.Add("CA_ROTOR_CT", CA_ROTOR_CT, "", 1e-6, 1e3,
        "Thrust coefficient of every rotor in the effectiveness matrix");
  p.Add("CA_ROTOR_KM", CA_ROTOR_KM, "m", 1e-6, 10.0,
        "Moment coefficient magnitude (yaw torque per thrust); the sign comes from the spin");
}

namespace {

// True when hz divides physics_hz into a whole number of steps.
bool DividesExactly(double physics_hz, double hz) {
  const double n = physics_hz / hz;
  return std::fabs(n - std::round(n)) <= 1e-9 * std::max(1.0, n);
}

}  // namespace

std::vector<ParamError> CascadeParams::Validate(double physics_rate_hz) const {
  std::vector<ParamError> errors;
  // related: the other keys the check compares (the loader blames whichever was set last).
  auto fail = [&errors](const std::string& key, const std::string& msg,
                        std::vector<std::string> related = {}) {
    errors.push_back({key, msg, std::move(related)});
  };

  // Per-field ranges and finiteness, from the one list Describe() writes.
  errors = RangeErrorsOf(*this);

  if (!(std::isfinite(physics_rate_hz) && physics_rate_hz > 0.0)) {
    fail("physics_rate_hz", "must be finite and > 0");
    return errors;
  }

  // Loop rates: whole numbers of physics steps, ordered outer <= inner.
  const struct {
    const char* key;
    double hz;
  } loops[] = {{"rate_loop_hz", rate_loop_hz},
               {"attitude_loop_hz", attitude_loop_hz},
               {"position_loop_hz", position_loop_hz}};
  for (const auto& loop : loops) {
    if (!(loop.hz > 0.0)) continue;  // reported above
    if (loop.hz > physics_rate_hz * (1.0 + 1e-12)) {
      fail(loop.key, "must be <= the physics rate " + std::to_string(physics_rate_hz) + " Hz",
           {kPhysicsRateRelated});
    } else if (!DividesExactly(physics_rate_hz, loop.hz)) {
      fail(loop.key,
           "must divide the physics rate " + std::to_string(physics_rate_hz) + " Hz exactly",
           {kPhysicsRateRelated});
    }
  }
  if (attitude_loop_hz > rate_loop_hz) {
    fail("attitude_loop_hz", "must be <= rate_loop_hz", {"rate_loop_hz"});
  }
  if (position_loop_hz > attitude_loop_hz) {
    fail("position_loop_hz", "must be <= attitude_loop_hz", {"attitude_loop_hz"});
  }

  if (Px4VersionKind() == Px4Version::kV1_14 && MPC_ACC_DECOUPLE != 1) {
    fail("MPC_ACC_DECOUPLE",
         "exists only in PX4 main: set px4_version = \"main\" for 0 (v1.14 "
         "always decouples, as 1)",
         {"px4_version"});
  }

  // Thrust ordering: a hover thrust outside (min, max) cannot be held.
  if (!(MPC_THR_MIN < MPC_THR_HOVER)) {
    fail("MPC_THR_HOVER", "must be > MPC_THR_MIN", {"MPC_THR_MIN"});
  }
  if (!(MPC_THR_HOVER < MPC_THR_MAX)) {
    fail("MPC_THR_HOVER", "must be < MPC_THR_MAX", {"MPC_THR_MAX"});
  }
  if (!(MPC_THR_MAX <= 1.0)) fail("MPC_THR_MAX", "must be <= 1");
  if (!(MPC_THR_XY_MARG < MPC_THR_MAX)) {
    fail("MPC_THR_XY_MARG", "must be < MPC_THR_MAX", {"MPC_THR_MAX"});
  }
  if (!(MPC_TILTMAX_AIR > 0.0 && MPC_TILTMAX_AIR <= 90.0)) {
    fail("MPC_TILTMAX_AIR", "must be in (0, 90] deg");
  }

  // Filters must sit below the Nyquist frequency of the loop that samples them.
  if (position_loop_hz > 0.0 && !(MPC_VELD_LP < 0.5 * position_loop_hz)) {
    fail("MPC_VELD_LP",
         "must be below the position loop's Nyquist frequency " +
             std::to_string(0.5 * position_loop_hz) + " Hz",
         {"position_loop_hz"});
  }
  if (rate_loop_hz > 0.0 && !(IMU_DGYRO_CUTOFF < 0.5 * rate_loop_hz)) {
    fail("IMU_DGYRO_CUTOFF",
         "must be below the rate loop's Nyquist frequency " + std::to_string(0.5 * rate_loop_hz) +
             " Hz",
         {"rate_loop_hz"});
  }
  if (rate_loop_hz > 0.0 && !(MC_YAW_TQ_CUTOFF < 0.5 * rate_loop_hz)) {
    fail("MC_YAW_TQ_CUTOFF",
         "must be below the rate loop's Nyquist frequency " + std::to_string(0.5 * rate_loop_hz) +
             " Hz",
         {"rate_loop_hz"});
  }
  return errors;
}

}  // namespace airpilot::control
