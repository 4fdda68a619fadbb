#include "py_envs.h"

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "experiments/run/env_memory.h"
#include "py_config.h"

namespace airpilot::python {
namespace {

std::unique_ptr<DroneSingle> MakeDroneEnv(const std::string& config,
                                          const std::vector<std::string>& sets, uint64_t seed,
                                          bool rgb_array) {
  LoadedRun run = Load(config, sets, /*needs_model=*/true);
  auto env = std::make_unique<DroneSingle>(seed, run.model, run.config.env);
  if (rgb_array) env->EnableRendering(run.config.render.video);
  return env;
}

std::unique_ptr<PendulumSingle> MakePendulumEnv(const std::string& config,
                                                const std::vector<std::string>& sets,
                                                uint64_t seed) {
  LoadedRun run = Load(config, sets, /*needs_model=*/false);
  return std::make_unique<PendulumSingle>(seed, run.config.pendulum);
}

std::shared_ptr<DroneVector> MakeDroneVecEnv(const std::string& config,
                                             const std::vector<std::string>& sets) {
  LoadedRun run = Load(config, sets, /*needs_model=*/true);
  CheckVecEnvMemory(*run.model, run.config.env, run.config.env.vec_env.num_envs);
  return std::make_shared<DroneVector>(std::make_shared<DroneVecEnv>(run.model, run.config.env));
}

std::shared_ptr<PendulumVector> MakePendulumVecEnv(const std::string& config,
                                                   const std::vector<std::string>& sets) {
  LoadedRun run = Load(config, sets, /*needs_model=*/false);
  return std::make_shared<PendulumVector>(
      std::make_shared<pendulum::PendulumVecEnv>(run.config.pendulum));
}

template <class T>
void BindVector(py::module_& m, const char* name) {
  py::class_<T, std::shared_ptr<T>>(m, name)
      .def_property_readonly("num_envs", &T::num_envs)
      .def_property_readonly("threads", &T::threads)
      .def("spec", &T::spec)
      .def("seed", &T::Seed)
      .def("reset", &T::Reset)
      .def("step", &T::Step);
}

}  // namespace

void BindEnvs(py::module_& m) {
  py::class_<DroneSingle>(m, "DroneEnv")
      .def(py::init(&MakeDroneEnv), py::arg("config"), py::arg("sets"), py::arg("seed"),
           py::arg("rgb_array") = false)
      .def("spec", &DroneSingle::spec)
      .def("seed", &DroneSingle::Seed)
      .def("reset", &DroneSingle::Reset)
      .def("step", &DroneSingle::Step)
      .def("render", &DroneSingle::Render)
      .def("position",
           [](DroneSingle& e) {
             EnvUse::Entry entry(e.use(), "position");
             return e.env().position();
           })
      .def("target", [](DroneSingle& e) {
        EnvUse::Entry entry(e.use(), "target");
        return e.env().target();
      });
  py::class_<PendulumSingle>(m, "PendulumEnv")
      .def(py::init(&MakePendulumEnv), py::arg("config"), py::arg("sets"), py::arg("seed"))
      .def("spec", &PendulumSingle::spec)
      .def("seed", &PendulumSingle::Seed)
      .def("reset", &PendulumSingle::Reset)
      .def("step", &PendulumSingle::Step);
  BindVector<DroneVector>(m, "DroneVecEnv");
  BindVector<PendulumVector>(m, "PendulumVecEnv");
  m.def("make_clover_vec_env", &MakeDroneVecEnv, py::arg("config"), py::arg("sets"));
  m.def("make_pendulum_vec_env", &MakePendulumVecEnv, py::arg("config"), py::arg("sets"));
}

}  // namespace airpilot::python
