#include "py_evaluate.h"

#include <optional>
#include <stdexcept>

#include "common/errors.h"
#include "experiments/config/controllers.h"
#include "experiments/results/evaluation_json.h"
#include "experiments/run/evaluation_report.h"
#include "experiments/run/policy_baselines.h"
#include "py_config.h"
#include "py_policy.h"

namespace airpilot::python {

namespace py = pybind11;

std::string EvaluateJson(py::object policy, const std::string& config_path,
                         std::vector<std::string> sets, const std::string& controller_name,
                         int episodes, uint64_t seed, const std::string& targets, double wind) {
  const ControllerInfo& controller = FindController(controller_name);
  sets.push_back("task.action_mode=" + controller.action_mode);
  // As `airpilot eval --wind`; any value but 0 goes to the key, whose check refuses NaN and < 0.
  if (wind != 0.0) {
    sets.push_back("disturbances.wind_mode=random_heading");
    sets.push_back("disturbances.wind_speed_max=" + std::to_string(wind));
  }
  LoadedRun run = Load(config_path, sets, /*needs_model=*/true);
  std::optional<Eigen::Vector3d> target;
  if (targets == "fixed") {
    const Vec3Param& t = run.config.evaluation.target;
    target = Eigen::Vector3d(t[0], t[1], t[2]);
  } else if (targets != "random") {
    throw BadInputError("targets must be \"random\" or \"fixed\", not \"" + targets + "\"");
  }
  ControllerFactory factory;
  if (controller.needs_policy) {
    if (policy.is_none()) {
      throw BadInputError("controller '" + controller_name + "' needs a policy");
    }
    factory =
        MakePolicyBaseline(controller_name,
                           PythonPolicy(std::move(policy), run.config.env.task.ObservationSize(),
                                        TaskParams::kActionSize),
                           run.config, run.model);
  } else {
    if (!policy.is_none()) {  // flown as if it were given, the result would look like its own
      std::string takers;
      for (const std::string& name : ControllerNames(/*with_policy=*/true)) {
        takers += (takers.empty() ? "" : ", ") + name;
      }
      throw BadInputError("controller '" + controller_name +
                          "' flies no policy: pass policy=None, or a controller that "
                          "takes one (" +
                          takers + ")");
    }
    factory = MakeBaseline(controller_name, run.model, run.config.env, run.config.baselines);
  }
  EvaluationReport report;
  {
    py::gil_scoped_release release;  // the policy takes the GIL back for each of its calls
    report = RunEvaluationReport(controller_name, factory, run.config.env, run.model, episodes,
                                 seed, wind, target);
  }
  return EvaluationJson(report);
}

}  // namespace airpilot::python
