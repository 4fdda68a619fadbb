#include "py_arrays.h"

#include <vector>

#include "experiments/results/json_writer.h"
#include "experiments/results/metrics_report.h"
#include "experiments/results/record_fields.h"

namespace airpilot::python {

py::dict SpecDict(const core::EnvSpec& s) {
  py::dict d;
  d["observation_size"] = s.observation_size;
  d["action_size"] = s.action_size;
  d["dtype"] = "float32";
  d["observation_low"] = Row(s.observation_low.data(), s.observation_size);
  d["observation_high"] = Row(s.observation_high.data(), s.observation_size);
  d["action_low"] = Row(s.action_low.data(), s.action_size);
  d["action_high"] = Row(s.action_high.data(), s.action_size);
  d["max_episode_steps"] = s.max_episode_steps;
  return d;
}

namespace {

std::string LegJson(const LegMetrics& leg) {
  JsonWriter j;
  j.BeginObject();
  WriteFields(j, LegFields(), leg);
  j.EndObject();
  return j.str();
}

}  // namespace

py::dict InfoDict(const StepInfo& info) {
  py::dict d;
  d["action_clipped"] = (info.flags & kActionClipped) != 0;
  d["action_invalid"] = (info.flags & kActionInvalid) != 0;
  d["diverged"] = (info.flags & kDiverged) != 0;
  d["crashed"] = (info.flags & kCrashed) != 0;
  d["out_of_bounds"] = (info.flags & kOutOfBounds) != 0;
  d["settled"] = (info.flags & kSettled) != 0;
  d["leg_done"] = (info.flags & kLegDone) != 0;
  d["episode_return"] = info.episode_return;
  d["episode_length"] = info.episode_length;
  if (info.flags & kLegDone) d["leg_json"] = LegJson(info.leg);
  return d;
}

py::dict InfoDict(const pendulum::PendulumEnv::Info&) { return py::dict(); }

py::dict InfoDict(const TrackStepInfo& info) {
  py::dict d;
  d["action_clipped"] = (info.flags & kActionClipped) != 0;
  d["action_invalid"] = (info.flags & kActionInvalid) != 0;
  d["diverged"] = (info.flags & kDiverged) != 0;
  d["crashed"] = (info.flags & kCrashed) != 0;
  d["out_of_bounds"] = (info.flags & kOutOfBounds) != 0;
  d["lap_done"] = info.lap_done;
  d["episode_return"] = info.episode_return;
  d["episode_length"] = info.episode_length;
  if (info.flags & kLegDone) {
    const TrackMetrics& m = info.metrics;
    py::dict t;
    t["rms_error_m"] = m.rms_error_m;
    t["max_error_m"] = m.max_error_m;
    t["rms_error_after_first_lap_m"] = m.rms_error_after_first_lap_m;
    t["on_track_share"] = m.on_track_share;
    t["energy_j"] = m.energy_j;
    t["max_tilt_deg"] = m.max_tilt_deg;
    t["duration_s"] = m.duration_s;
    t["laps"] = m.laps;
    t["crashed"] = m.crashed;
    t["diverged"] = m.diverged;
    t["invalid_actions"] = m.invalid_actions;
    d["track"] = t;
  }
  return d;
}

void CheckAction(const FloatArray& a, int size) {
  if (a.ndim() != 1 || a.shape(0) != size) {
    std::string shape = "(";
    for (py::ssize_t k = 0; k < a.ndim(); ++k) {
      shape += (k ? ", " : "") + std::to_string(a.shape(k));
    }
    shape += a.ndim() == 1 ? ",)" : ")";
    throw py::value_error("action must have shape (" + std::to_string(size) + ",), got " + shape);
  }
}

}  // namespace airpilot::python
