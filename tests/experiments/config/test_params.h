// Test-only params structs covering every ParamKind -> Sections the config layer loads into;
// the layer itself never sees these types, only their ParamLists.
#pragma once

#include <string>
#include <vector>

#include "common/params.h"
#include "experiments/config/section.h"

namespace airpilot::config::testing {

struct GainsParams {
  double MPC_XY_P = 0.95;
  double MPC_XY_VEL_MAX = 12.0;
  double MPC_XY_CRUISE = 5.0;
  int MPC_LOOPS = 4;
  bool MPC_USE_FF = true;

  void Describe(ParamList& list) {
    list.Add("MPC_XY_P", MPC_XY_P, "1/s", 0.0, 10.0, "Horizontal position P gain");
    list.Add("MPC_XY_VEL_MAX", MPC_XY_VEL_MAX, "m/s", 0.0, 20.0, "Horizontal speed limit");
    list.Add("MPC_XY_CRUISE", MPC_XY_CRUISE, "m/s", 0.0, 20.0, "Cruise speed");
    list.Add("MPC_LOOPS", MPC_LOOPS, "", 1, 100, "Controller substeps per env step");
    list.Add("MPC_USE_FF", MPC_USE_FF, "Feed forward the setpoint velocity");
  }
  std::vector<ParamError> Validate() const {
    std::vector<ParamError> errors;
    if (MPC_XY_CRUISE > MPC_XY_VEL_MAX) {
      errors.push_back({"MPC_XY_CRUISE", "must not exceed MPC_XY_VEL_MAX", {"MPC_XY_VEL_MAX"}});
    }
    if (MPC_LOOPS % 2 != 0) errors.push_back({"MPC_LOOPS", "must be even"});
    return errors;
  }
};

struct TaskParams {
  std::string name = "hover";
  std::string wind_mode = "none";
  Vec3Param target = {0.0, 0.0, 1.5};
  double tolerance = 0.1;
  double tiny = 1e-7;
  double free = 0.0;  // unbounded both ways

  void Describe(ParamList& list) {
    list.Add("name", name, "Task label | shown in plots");
    list.AddChoice("wind_mode", wind_mode, {"none", "constant", "turbulent"}, "Wind model");
    list.Add("target", target, "m", -10.0, 10.0, "Goal position, ENU");
    list.Add("tolerance", tolerance, "m", 1e-9, 1.0, "Reach radius");
    list.Add("tiny", tiny, "", 0.0, 1.0, "A small number");
    list.Add("free", free, "", -1e300, 1e300, "Anything finite");
  }
  std::vector<ParamError> Validate() const {
    std::vector<ParamError> errors;
    if (target[2] < tolerance) {
      errors.push_back({"target", "z must be at least tolerance", {"tolerance"}});
    }
    return errors;
  }
};

// Owns one of each struct and the Sections pointing into them; not copyable, since the
// sections hold pointers to these very members.
struct TestConfig {
  GainsParams gains;
  TaskParams task;
  std::vector<Section> sections;

  TestConfig() {
    Section g{"cascade", {}, [this] { return gains.Validate(); }};
    gains.Describe(g.params);
    Section t{"task", {}, [this] { return task.Validate(); }};
    task.Describe(t.params);
    sections.push_back(std::move(g));
    sections.push_back(std::move(t));
  }
  TestConfig(const TestConfig&) = delete;
  TestConfig& operator=(const TestConfig&) = delete;
};

}  // namespace airpilot::config::testing
