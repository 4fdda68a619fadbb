// DrydenTurbulence: wind speed at 20 ft + altitude + airspeed + unit white noise (Rng) -> exactly
// discretised MIL-F-8785C Dryden shaping filters -> gust velocity (m/s) in the wind frame.
//
// Model (MIL-F-8785C, low altitude h < 1000 ft, h in feet inside the formulas):
//   L_w = h,  L_u = L_v = h / (0.177 + 0.000823 h)^1.2
//   sigma_w = 0.1 W20,  sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4
//   H_u(s) = sigma_u sqrt(2 L_u / (pi V)) / (1 + (L_u / V) s)
//   H_v(s), H_w(s) = sigma sqrt(L / (pi V)) (1 + sqrt(3) (L / V) s) / (1 + (L / V) s)^2
// W20 is the mean wind speed 20 ft above ground; the spec's intensity classes name it: light
// 15 kt, moderate 30 kt, severe 45 kt. We keep that standard definition (sigma from the class,
// not from the episode's mean wind) so that the gust level is a setting of its own.
//
// Discretisation: each filter is a linear SDE driven by white noise. Over a step dt the exact
// transition is e^(A dt) and the exact noise covariance Q = int_0^dt e^(A t) B B' e^(A' t) dt,
// both in closed form here; so the discrete output has the Dryden variance and autocorrelation
// (u: sigma^2 exp(-tau V / L); v, w: sigma^2 exp(-tau V / L) (1 - tau V / (2 L))) at any dt.
// The states are kept normalised to unit scale: a change of airspeed or altitude between steps
// rescales the gust instead of kicking a transient into it.
//
// Wind frame: u along the mean wind's horizontal direction, v 90 deg to its left, w up (the spec's
// axes are aircraft axes with w down and v right; the spectra are even, so only the labels move).
#pragma once

#include <Eigen/Core>

#include "common/rng.h"
#include "envs/disturbances/disturbance_params.h"

namespace airpilot::disturbances {

inline constexpr double kFeetToMetres = 0.3048;
inline constexpr double kKnotsToMps = 1852.0 / 3600.0;
// The low-altitude formulas send the scale lengths to zero at the ground and stop at 1000 ft;
// altitudes are clamped to [10 ft, 1000 ft] (10 ft is the lowest the spec's handbooks plot).
inline constexpr double kDrydenMinAltitudeM = 10.0 * kFeetToMetres;
inline constexpr double kDrydenMaxAltitudeM = 1000.0 * kFeetToMetres;
// Taylor's frozen-turbulence hypothesis (time = distance / V) breaks down as V -> 0, where the
// filters' time constants L / V would grow without bound; a hovering drone still sees eddies
// drift past, so V is floored at 1 m/s.
inline constexpr double kDrydenMinAirspeedMps = 1.0;

// Intensities and scale lengths of the three components.
struct DrydenScales {
  double sigma_u = 0.0, sigma_v = 0.0, sigma_w = 0.0;     // m/s
  double length_u = 0.0, length_v = 0.0, length_w = 0.0;  // m
};

// W20 (m/s) for an intensity class: 15, 30, 45 kt.
double WindSpeedAt20Ft(TurbulenceIntensity intensity);

// The MIL-F-8785C low-altitude sigmas and scale lengths for W20 (m/s) and altitude (m above
// ground, clamped to [kDrydenMinAltitudeM, kDrydenMaxAltitudeM]).
DrydenScales LowAltitudeScales(double wind_speed_20ft_mps, double altitude_m);

// Rotates a wind-frame vector (u, v, w) into ENU. The wind frame's u axis is the horizontal
// direction of mean_wind_enu; below 1e-6 m/s of horizontal mean wind it is east.
Eigen::Vector3d WindFrameToEnu(const Eigen::Vector3d& uvw, const Eigen::Vector3d& mean_wind_enu);

class DrydenTurbulence {
 public:
  // W20 in m/s; 0 gives zero gusts (the noise is still drawn, so the Rng advances the same way).
  void Configure(double wind_speed_20ft_mps);
  void Configure(TurbulenceIntensity intensity) { Configure(WindSpeedAt20Ft(intensity)); }

  // Draws the filter states from their stationary distribution, so that gusts have the Dryden
  // statistics from the first step instead of ramping up from calm over a few L / V.
  void Reset(Rng& rng);

  // Advances dt seconds (dt > 0) and returns the gust (m/s) in the wind frame (u, v, w).
  // altitude_m: above ground; airspeed_mps: speed of the drone relative to the mean wind.
  // Draws exactly five normals per call.
  Eigen::Vector3d Update(double dt, double altitude_m, double airspeed_mps, Rng& rng);

  double wind_speed_20ft() const { return w20_; }
  const Eigen::Vector3d& gust() const { return gust_; }  // the last Update's output

  // Every member, for checkpoints (common/binary_io.h Field): list each member added.
  template <typename Self, typename Visit>
  static void Fields(Self& s, Visit&& visit) {
    visit(s.w20_, s.u_, s.v_, s.w_, s.gust_);
  }

 private:
  double w20_ = 0.0;  // m/s
  // Normalised filter states, a = V / L, n unit white noise. u' = -a u + sqrt(2 a) n has unit
  // variance; (v, w) each follow s1' = -a s1 + sqrt(a) n, s2' = a (s1 - s2), whose output
  // sqrt(3) s1 + (1 - sqrt(3)) s2 has unit variance and the Dryden lateral spectrum.
  double u_ = 0.0;
  Eigen::Vector2d v_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d w_ = Eigen::Vector2d::Zero();
  Eigen::Vector3d gust_ = Eigen::Vector3d::Zero();
};

}  // namespace airpilot::disturbances
