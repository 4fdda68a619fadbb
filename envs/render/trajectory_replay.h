// TrajectoryReplay: a stored Trajectory + a time -> the drone's pose at that time (interpolated
// or held), the trail flown so far (thinned once), the current target and the overlay text.
// Pure bookkeeping, no GL: what SceneRenderer draws for one view.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <span>
#include <string>
#include <vector>

#include "common/errors.h"
#include "envs/trajectory.h"

namespace airpilot::render {

// Throws BadInputError naming `label` and the first bad sample: no samples, a non-finite
// or zero attitude, a non-finite position, velocity, target or gain, or times that go backwards.
void CheckTrajectory(const Trajectory& run, const std::string& label);

// Indices of the samples that keep the polyline of their positions within `tolerance` (m) of
// every sample (Ramer-Douglas-Peucker); always the first and the last.
std::vector<int> SimplifyPath(const std::vector<TrajectorySample>& samples, double tolerance);

struct ReplayState {
  double time_s = 0.0;
  int sample = 0;  // the last sample at or before time_s (0 before the first)
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d target = Eigen::Vector3d::Zero();  // held: targets jump, they do not glide
  Eigen::Vector3d gains = Eigen::Vector3d::Zero();   // held: one action per agent step
};

inline constexpr double kTimeTolerance = 1e-9;  // s: a frame this close to a sample shows it

// The state at `time_s`: before the first sample the first, after the last the last; between two
// samples either the earlier one exactly (`interpolate` false: zero-order hold) or position and
// velocity lerped and attitude slerped between them.
ReplayState StateAt(const Trajectory& run, double time_s, bool interpolate);

class TrajectoryReplay {
 public:
  // The trail leaves out samples that move it less than this off its drawn polyline (about a
  // pixel of a 1280x720 frame of the 8 m scene).
  static constexpr double kTrailTolerance = 0.01;  // m
  static constexpr int kMaxTrailPoints = 2000;     // the tolerance doubles until the trail fits
  static constexpr int kMaxPlannedPoints = 2000;

  // `run` must outlive this and pass CheckTrajectory.
  TrajectoryReplay(const Trajectory& run, bool interpolate);

  // Moves to `time_s`; then state(), trail() and the overlay describe that time.
  void Seek(double time_s);

  const ReplayState& state() const { return state_; }
  // Thinned samples flown up to now (the current position is drawn on as the head).
  std::span<const Eigen::Vector3d> trail() const;
  std::span<const Eigen::Vector3d> planned() const { return planned_; }
  const char* overlay_titles() const { return kTitles; }
  const char* overlay_values() const { return values_; }
  // Direction of travel, start to end, in degrees about z (MuJoCo's camera azimuth); `fallback`
  // when the run barely moved horizontally.
  double TravelAzimuth(double fallback) const;
  double first_time() const { return run_.samples.front().time_s; }
  double last_time() const { return run_.samples.back().time_s; }

 private:
  static constexpr const char* kTitles = "Time\nError\nSpeed\nKp Ki Kd\nController";
  const Trajectory& run_;
  bool interpolate_;
  ReplayState state_;
  std::vector<Eigen::Vector3d> trail_points_;
  std::vector<int> trail_samples_;  // sample index of each trail point
  int trail_visible_ = 0;
  std::vector<Eigen::Vector3d> planned_;
  char values_[256] = "";  // formatted in place: no allocation per frame
};

}  // namespace airpilot::render
