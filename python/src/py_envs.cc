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

// The env train.task names (train.env's when empty), made by its registry entry's factory and
// bound by the type that factory makes: a drone env of the AirPilot task or a pendulum (a task
// of another type needs its own binding first: ValueError naming it).
py::object MakeTaskEnv(const std::string& config, const std::vector<std::string>& sets,
                       uint64_t seed, bool rgb_array) {
  LoadedRun run = Load(config, sets, /*needs_model=*/false);
  const EnvEntry& entry = run.config.env_entry();
  if (entry.drone) run.model = LoadModel(run.config.env, Models());
  const std::unique_ptr<core::VectorEnv> probe =
      entry.make_vec_env(run.config, run.model, {1, 1, seed});
  if (dynamic_cast<DroneVecEnv*>(probe.get())) {
    auto env = std::make_unique<DroneSingle>(seed, run.model, run.config.env);
    if (rgb_array) env->EnableRendering(run.config.render.video);
    return py::cast(std::move(env));
  }
  if (rgb_array) {
    throw py::value_error(
        "render_mode 'rgb_array' is offered by the Clover env only (the drone's AirPilot task), "
        "not by train.task = \"" +
        entry.name + "\"");
  }
  if (dynamic_cast<pendulum::PendulumVecEnv*>(probe.get())) {
    return py::cast(std::make_unique<PendulumSingle>(seed, run.config.pendulum));
  }
  if (dynamic_cast<TrackVecEnv*>(probe.get())) {
    return py::cast(std::make_unique<TrackSingle>(seed, run.model, run.config.env,
                                                  TrackParamsOf(run.config.env, run.config.track)));
  }
  throw py::value_error("train.task = \"" + entry.name +
                        "\" has no Python binding yet (python/src/py_envs.cc)");
}

py::object MakeTaskVecEnv(const std::string& config, const std::vector<std::string>& sets) {
  LoadedRun run = Load(config, sets, /*needs_model=*/false);
  const EnvEntry& entry = run.config.env_entry();
  const core::VecEnvOptions options = entry.vec_env_options(run.config);
  if (entry.drone) {
    run.model = LoadModel(run.config.env, Models());
    CheckVecEnvMemory(*run.model, run.config.env, options.num_envs);
  }
  std::unique_ptr<core::VectorEnv> vec = entry.make_vec_env(run.config, run.model, options);
  if (auto* drone = dynamic_cast<DroneVecEnv*>(vec.get())) {
    vec.release();
    return py::cast(std::make_shared<DroneVector>(std::shared_ptr<DroneVecEnv>(drone)));
  }
  if (auto* swing = dynamic_cast<pendulum::PendulumVecEnv*>(vec.get())) {
    vec.release();
    return py::cast(
        std::make_shared<PendulumVector>(std::shared_ptr<pendulum::PendulumVecEnv>(swing)));
  }
  if (auto* track = dynamic_cast<TrackVecEnv*>(vec.get())) {
    vec.release();
    return py::cast(std::make_shared<TrackVector>(std::shared_ptr<TrackVecEnv>(track)));
  }
  throw py::value_error("train.task = \"" + entry.name +
                        "\" has no Python binding yet (python/src/py_envs.cc)");
}

// The entry train.task names in this config: what Python needs to set its VecEnv's keys.
py::dict TaskOf(const std::string& config, const std::vector<std::string>& sets) {
  const LoadedRun run = Load(config, sets, /*needs_model=*/false);
  const EnvEntry& e = run.config.env_entry();
  py::dict d;
  d["name"] = e.name;
  d["drone"] = e.drone;
  d["num_envs_key"] = e.vec_env_keys.num_envs;
  d["threads_key"] = e.vec_env_keys.threads;
  d["seed_key"] = e.vec_env_keys.seed;
  d["metrics"] = e.metrics;
  return d;
}

// The built-in registry's entries, in order: name, aliases, doc.
py::list Tasks() {
  py::list out;
  for (const EnvEntry& e : BuiltinEnvs().entries()) {
    py::dict d;
    d["name"] = e.name;
    d["aliases"] = e.aliases;
    d["doc"] = e.doc;
    d["drone"] = e.drone;
    d["metrics"] = e.metrics;
    out.append(std::move(d));
  }
  return out;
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
  py::class_<TrackSingle>(m, "TrackEnv")
      .def("spec", &TrackSingle::spec)
      .def("seed", &TrackSingle::Seed)
      .def("reset", &TrackSingle::Reset)
      .def("step", &TrackSingle::Step)
      .def("render", &TrackSingle::Render)
      .def("position",
           [](TrackSingle& e) {
             EnvUse::Entry entry(e.use(), "position");
             return e.env().position();
           })
      .def("target", [](TrackSingle& e) {  // the reference's position now
        EnvUse::Entry entry(e.use(), "target");
        return e.env().task().reference().position;
      });
  BindVector<DroneVector>(m, "DroneVecEnv");
  BindVector<TrackVector>(m, "TrackVecEnv");
  BindVector<PendulumVector>(m, "PendulumVecEnv");
  m.def("make_clover_vec_env", &MakeDroneVecEnv, py::arg("config"), py::arg("sets"));
  m.def("make_pendulum_vec_env", &MakePendulumVecEnv, py::arg("config"), py::arg("sets"));
  m.def("make_env", &MakeTaskEnv, py::arg("config"), py::arg("sets"), py::arg("seed"),
        py::arg("rgb_array") = false);
  m.def("make_vec_env", &MakeTaskVecEnv, py::arg("config"), py::arg("sets"));
  m.def("task_of", &TaskOf, py::arg("config"), py::arg("sets"));
  m.def("tasks", &Tasks);
}

}  // namespace airpilot::python
