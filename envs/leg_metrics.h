// LegTracker: per agent step (true position, tilt, energy) of one start->target leg -> settle
// detection and the paper's metrics (docs/metrics.md) when the leg ends.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <vector>

#include "common/binary_io.h"

namespace airpilot {

struct LegMetrics {
  int leg_index = 0;                                 // 0 for the first leg of an episode
  Eigen::Vector3d start = Eigen::Vector3d::Zero();   // m, ENU
  Eigen::Vector3d target = Eigen::Vector3d::Zero();  // m, ENU
  double distance_m = 0.0;                           // Eq. 8
  bool settled = false;                              // stayed settle_steps in tolerance
  double settling_time_s = std::numeric_limits<double>::infinity();  // final entry into tolerance
  double effective_speed_mps = 0.0;  // Eq. 9; 0 when not settled (as the paper plots it)
  // Mean distance over the leg's last settle_steps steps; NaN for a diverged leg, whose state
  // has no meaningful distance (never 0: that would read as a perfect flight).
  double nav_error_m = 0.0;
  double final_error_m = 0.0;  // distance at the leg's end; NaN for a diverged leg
  double overshoot_m = 0.0;    // furthest past the target along start->target, >= 0
  bool passed_target = false;  // the drone went past the target plane at least once
  double energy_j = 0.0;       // rotor shaft work
  double max_tilt_deg = 0.0;
  double duration_s = 0.0;
  bool crashed = false;
  bool diverged = false;    // the physics went non-finite (or ran away) on this leg
  int invalid_actions = 0;  // agent steps whose action had a non-finite component (replaced)

  // Every member, for checkpoints (common/binary_io.h Field): list each member added.
  template <typename Self, typename Visit>
  static void Fields(Self& s, Visit&& visit) {
    visit(s.leg_index, s.start, s.target, s.distance_m, s.settled, s.settling_time_s,
          s.effective_speed_mps, s.nav_error_m, s.final_error_m, s.overshoot_m, s.passed_target,
          s.energy_j, s.max_tilt_deg, s.duration_s, s.crashed, s.diverged, s.invalid_actions);
  }
};

class LegTracker {
 public:
  // Sizes the window once; Begin/Update never allocate.
  void Configure(int settle_steps, double tolerance, double agent_dt);
  void Begin(int leg_index, const Eigen::Vector3d& start, const Eigen::Vector3d& target);
  // One agent step ended at `position`. Returns true on the step the leg settles.
  bool Update(const Eigen::Vector3d& position, double max_tilt_deg, double energy_j);
  // One agent step ended with the physics diverged: it counts as a step of the leg, but its
  // position is not a measurement, so the leg's errors become NaN.
  void Diverge();
  // The action of the current step had a non-finite component (it was replaced).
  void CountInvalidAction() { ++metrics_.invalid_actions; }
  // Metrics of the leg so far (settled or cut short by the episode's end).
  LegMetrics MetricsSoFar(bool crashed) const;

  // The whole state, for checkpoints (common/binary_io.h).
  void Write(BinaryWriter& out) const;
  void Read(BinaryReader& in);

  const Eigen::Vector3d& target() const { return metrics_.target; }
  double distance_to_target() const { return last_distance_; }
  int steps() const { return steps_; }

 private:
  int settle_steps_ = 50;
  double tolerance_ = 0.1;
  double dt_ = 0.04;
  LegMetrics metrics_;
  Eigen::Vector3d direction_ = Eigen::Vector3d::Zero();  // unit start->target
  int steps_ = 0;
  int in_tolerance_streak_ = 0;
  double last_distance_ = 0.0;
  std::vector<double> window_;  // last settle_steps distances, a ring
  int window_count_ = 0;
  double window_sum_ = 0.0;
};

}  // namespace airpilot
