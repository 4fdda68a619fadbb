// WindModel: DisturbanceParams + Rng -> per-episode mean wind (Reset) -> + Dryden gusts each
// physics step (Update) -> wind velocity (m/s) in the world frame ENU, uniform in space.
// The env hands the result to the aerodynamics (e.g. mjOption.wind); it is the velocity of the
// air, so a wind of +x blows towards the east.
#pragma once

#include <Eigen/Core>

#include "common/rng.h"
#include "envs/disturbances/disturbance_params.h"
#include "envs/disturbances/dryden_turbulence.h"

namespace airpilot::disturbances {

class WindModel {
 public:
  // Draws the episode's mean wind and restarts the gusts. Rng use: "random" draws two uniforms
  // (speed, heading), gusts draw five normals; "off" and "constant" without gusts draw nothing.
  void Reset(const DisturbanceParams& params, Rng& rng);

  // Advances dt seconds; returns mean + gust (m/s, ENU). position_enu (m) gives the altitude for
  // the gust scales unless params.altitude_m > 0; the airspeed the gusts see is
  // |drone_velocity_enu - mean|: relative to the mean air, so gusts do not feed back on themselves.
  Eigen::Vector3d Update(double dt, const Eigen::Vector3d& position_enu,
                         const Eigen::Vector3d& drone_velocity_enu, Rng& rng);

  const Eigen::Vector3d& mean() const { return mean_; }  // m/s, ENU, fixed per episode
  const Eigen::Vector3d& gust() const { return gust_; }  // m/s, ENU, last Update's gust
  const Eigen::Vector3d& wind() const { return wind_; }  // m/s, ENU, last Update's total
  bool gusts_enabled() const { return gusts_enabled_; }
  const DrydenTurbulence& turbulence() const { return dryden_; }

  // Every member, for checkpoints (common/binary_io.h Field): list each member added.
  template <typename Self, typename Visit>
  static void Fields(Self& s, Visit&& visit) {
    visit(s.mean_, s.gust_, s.wind_, s.gusts_enabled_, s.fixed_altitude_m_, s.dryden_);
  }

 private:
  Eigen::Vector3d mean_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d gust_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d wind_ = Eigen::Vector3d::Zero();
  bool gusts_enabled_ = false;
  double fixed_altitude_m_ = 0.0;  // 0: take the altitude from the position each step
  DrydenTurbulence dryden_;
};

}  // namespace airpilot::disturbances
