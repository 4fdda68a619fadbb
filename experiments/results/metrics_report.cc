#include "experiments/results/metrics_report.h"

#include <fmt/format.h>

namespace airpilot {

void WriteLegFields(JsonWriter& j, const LegMetrics& leg) {
  j.Value("leg", leg.leg_index)
      .Vector3("start", leg.start)
      .Vector3("target", leg.target)
      .Value("distance_m", leg.distance_m)
      .Value("settled", leg.settled)
      .Value("nav_error_m", leg.nav_error_m)
      .Value("final_error_m", leg.final_error_m)
      .Value("effective_speed_mps", leg.effective_speed_mps)
      .Value("settling_time_s", leg.settling_time_s)
      .Value("overshoot_m", leg.overshoot_m)
      .Value("passed_target", leg.passed_target)
      .Value("energy_j", leg.energy_j)
      .Value("max_tilt_deg", leg.max_tilt_deg)
      .Value("duration_s", leg.duration_s)
      .Value("crashed", leg.crashed);
}

std::string LegTable(const std::vector<LegMetrics>& legs) {
  std::string out = fmt::format("{:>3} {:>22} {:>8} {:>7} {:>11} {:>10} {:>10} {:>9} {:>9} {:>8}\n",
                                "#", "target (m)", "settled", "nav_err", "eff_speed", "settling",
                                "overshoot", "energy", "max_tilt", "crashed");
  for (size_t row = 0; row < legs.size(); ++row) {
    const LegMetrics& l = legs[row];
    out += fmt::format(
        "{:>3} {:>22} {:>8} {:>6.3f}m {:>7.3f}m/s {:>9.2f}s {:>9.3f}m {:>8.0f}J {:>7.1f}deg "
        "{:>8}\n",
        row, fmt::format("({:.2f}, {:.2f}, {:.2f})", l.target.x(), l.target.y(), l.target.z()),
        l.settled ? "yes" : "no", l.nav_error_m, l.effective_speed_mps, l.settling_time_s,
        l.overshoot_m, l.energy_j, l.max_tilt_deg, l.crashed ? "yes" : "no");
  }
  return out;
}

}  // namespace airpilot
