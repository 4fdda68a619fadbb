#include "envs/drone.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "envs/aero_model.h"
#include "envs/frames.h"
#include "envs/step_state.h"

namespace airpilot {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;
// Beyond this speed (m/s) or angular rate (rad/s) the state is treated as diverged: long before
// MuJoCo's own "huge value" check would reset the data behind our back.
constexpr double kMaxFiniteVelocity = 1e3;

}  // namespace

Drone::Drone(std::shared_ptr<const QuadrotorModel> model, const ModelParams& model_params,
             const control::CascadeParams& cascade, const disturbances::DisturbanceParams& dist,
             double step_rate_hz)
    : model_(std::move(model)),
      model_params_(model_params),
      cascade_params_(cascade),
      dist_(dist),
      state_(control::Cascade(cascade, model_->geometry(), model_->physics_rate_hz()),
             control::MotorModel(model_->rotor())) {
  // A copy costs the whole model (textures included, megabytes): only when mass or inertia vary.
  // Another mass set than the MJCF's: the airframe's [mass_sets] (checked by the config).
  const MassSetData* mass_set = nullptr;
  if (model_params_.mass_set != "file") {
    const auto& sets = model_->airframe().mass_sets;
    const auto it = sets.find(model_params_.mass_set);
    if (it == sets.end()) {
      throw ModelError(model_->airframe().toml_path + ": no [mass_sets." + model_params_.mass_set +
                       "] (model.mass_set)");
    }
    mass_set = &it->second;
  }
  if (mass_set || dist_.randomize_mass > 0 || dist_.randomize_inertia > 0) {
    own_model_ = mj_copyModel(nullptr, model_->model());
    if (!own_model_) throw std::runtime_error("MuJoCo could not copy the model");
  }
  m_ = own_model_ ? own_model_ : model_->model();
  data_ = mj_makeData(m_);
  if (!data_) throw std::runtime_error("MuJoCo could not allocate the data");
  physics_dt_ = m_->opt.timestep;
  const double step_dt = 1.0 / step_rate_hz;
  physics_per_step_ = static_cast<int>(std::lround(step_dt / physics_dt_));
  const int body = model_->ids().body;
  nominal_mass_ = m_->body_mass[body];
  nominal_inertia_ = Eigen::Vector3d(m_->body_inertia + 3 * body);
  if (mass_set) {
    nominal_mass_ = mass_set->mass;
    nominal_inertia_ = mass_set->inertia;
  }
  nominal_rotor_ = model_->rotor();
  state_.sensors.Configure(dist_, physics_dt_);
  state_.motor_noise.Configure(dist_);
}

Drone::~Drone() {
  mj_deleteData(data_);
  if (own_model_) mj_deleteModel(own_model_);
}

void Drone::Seed(uint64_t seed) {
  state_.wind_rng.Seed(seed, 1);
  state_.sensor_rng.Seed(seed, 2);
  state_.motor_rng.Seed(seed, 3);
}

void Drone::ApplyScalesToModel() {
  if (!own_model_) return;  // shared: mass and inertia are the file's, scales are 1
  mjModel* m = own_model_;
  const int body = model_->ids().body;
  m->body_mass[body] = nominal_mass_ * state_.scales.mass;
  for (int i = 0; i < 3; ++i) {
    m->body_inertia[3 * body + i] = nominal_inertia_[i] * state_.scales.inertia;
  }
}

void Drone::Reset(const Eigen::Vector3d& position, Rng& randomisation_rng) {
  const QuadrotorIds& ids = model_->ids();
  mj_resetDataKeyframe(m_, data_, ids.hover_key);
  for (int i = 0; i < 3; ++i) data_->qpos[ids.qpos_adr + i] = position[i];
  for (int i = 0; i < 6; ++i) data_->qvel[ids.qvel_adr + i] = 0.0;

  state_.scales = disturbances::SamplePhysicalScales(dist_, randomisation_rng);
  ApplyScalesToModel();
  control::RotorParams rotor = nominal_rotor_;
  rotor.motor_constant *= state_.scales.motor_constant;
  state_.motors.set_params(rotor);

  const double gravity = -m_->opt.gravity[2];
  const double hover_u = state_.motors.HoverCommand(m_->body_mass[ids.body], gravity);
  const control::RotorParams& params = state_.motors.params();
  const double hover_w = params.command_scale * hover_u + params.command_offset;
  state_.motors.Reset(Eigen::Vector4d::Constant(hover_w));
  const Eigen::Vector4d thrust = state_.motors.Thrust();
  for (int i = 0; i < 4; ++i) data_->ctrl[ids.actuator[i]] = thrust[i];
  mj_forward(m_, data_);

  state_.cascade.Reset();
  state_.cascade.SetHoverThrust(cascade_params_.MPC_USE_HTE ? hover_u
                                                            : cascade_params_.MPC_THR_HOVER);
  state_.wind.Reset(dist_, state_.wind_rng);
  state_.wind_velocity = state_.wind.mean();
  if (dist_.noise_randomize || dist_.latency_randomize) {
    // The buffer was sized for the largest latency at construction: no allocation here.
    disturbances::NoiseStds noise = dist_.Noise();
    if (dist_.noise_randomize) {
      const double s = state_.sensor_rng.Uniform();
      noise = {noise.position * s, noise.velocity * s, noise.attitude * s, noise.rate * s};
    }
    int latency = dist_.LatencySteps(physics_dt_);
    if (dist_.latency_randomize) {
      latency = std::min(latency, static_cast<int>(state_.sensor_rng.Uniform() * (latency + 1)));
    }
    state_.sensors.Configure(latency, noise);
  }
  const disturbances::Measurement truth = ReadTruth();
  state_.sensors.Reset(truth);
  state_.measurement = truth;
  state_.velocity_setpoint.setZero();
  state_.position_setpoint = position;
  state_.diverged = false;
}

void Drone::SetVelocitySetpoint(const Eigen::Vector3d& velocity, double yaw) {
  state_.velocity_setpoint = velocity;
  state_.cascade.SetVelocitySetpoint(frames::EnuToNed(velocity), frames::EnuYawToNed(yaw));
}

void Drone::SetPositionSetpoint(const Eigen::Vector3d& position, double yaw) {
  state_.position_setpoint = position;
  state_.cascade.SetPositionSetpoint(frames::EnuToNed(position), frames::EnuYawToNed(yaw));
}

void Drone::SetPositionSetpoint(const Eigen::Vector3d& position, const Eigen::Vector3d& velocity_ff,
                                double yaw) {
  state_.position_setpoint = position;
  state_.velocity_setpoint = velocity_ff;
  state_.cascade.SetPositionSetpoint(frames::EnuToNed(position), frames::EnuToNed(velocity_ff),
                                     frames::EnuYawToNed(yaw));
}

disturbances::Measurement Drone::ReadTruth() const {
  const QuadrotorIds& ids = model_->ids();
  const mjtNum* s = data_->sensordata;
  disturbances::Measurement m;
  m.position = Eigen::Vector3d(s + ids.sensor_position);
  const mjtNum* q = s + ids.sensor_attitude;
  m.attitude = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
  m.velocity = Eigen::Vector3d(s + ids.sensor_linear_velocity);
  m.body_rates = Eigen::Vector3d(s + ids.sensor_body_rates);
  return m;
}

bool Drone::StateIsFinite() const {
  const QuadrotorIds& ids = model_->ids();
  for (int i = 0; i < 7; ++i) {
    if (!std::isfinite(data_->qpos[ids.qpos_adr + i])) return false;
  }
  for (int i = 0; i < 6; ++i) {
    const double v = data_->qvel[ids.qvel_adr + i];
    if (!std::isfinite(v) || std::abs(v) > kMaxFiniteVelocity) return false;
  }
  return true;
}

void Drone::SensePhysicsStep() {
  mj_step1(m_, data_);  // positions, velocities and sensors of the current state
  truth_ = ReadTruth();
  state_.wind_velocity =
      state_.wind.Update(physics_dt_, truth_.position, truth_.velocity, state_.wind_rng);
  state_.measurement = state_.sensors.Update(truth_, state_.sensor_rng);
  const disturbances::Measurement& meas = state_.measurement;
  vehicle_.position = frames::EnuToNed(meas.position);
  vehicle_.velocity = frames::EnuToNed(meas.velocity);
  vehicle_.attitude = frames::EnuFluToNedFrd(meas.attitude);
  vehicle_.body_rates = frames::FluToFrd(meas.body_rates);
}

void Drone::SpinRotors() {
  if (motors_cut_) {
    // Below any command, under the armed idle speed (command_offset): the reference speed
    // clamps to 0 and the rotors spin down to a stop.
    state_.motors.Update(Eigen::Vector4d::Constant(std::numeric_limits<double>::lowest()),
                         physics_dt_);
    state_.cascade.Reset();  // no integrator winds up while nothing flies
  } else {
    state_.motors.Update(state_.cascade.outputs().motors, physics_dt_);
  }
}

void Drone::ApplyRotorForces(double& energy_j, double& min_cos_tilt) {
  const QuadrotorIds& ids = model_->ids();

  // mj_step1 has the body's rotation matrix already (row-major, body FLU -> world ENU).
  const RotationMap rotation(data_->xmat + 9 * ids.body);
  const AeroInput aero_in{rotation, truth_.velocity - state_.wind_velocity,
                          state_.motors.rot_velocity()};
  const AeroOutput aero = ComputeAero(aero_in, *model_, model_params_);
  const Eigen::Vector4d thrust =
      state_.motor_noise.Apply(state_.motors.Thrust(aero.axial_speed), state_.motor_rng);
  const Eigen::Vector4d& w = state_.motors.rot_velocity();
  const double km = state_.motors.params().moment_constant;
  // A local sum: through the reference, every term waited for the last one's store and load.
  double energy = energy_j;
  for (int i = 0; i < 4; ++i) {
    const int a = ids.actuator[i];
    const double ctrl =
        std::clamp(thrust[i], m_->actuator_ctrlrange[2 * a], m_->actuator_ctrlrange[2 * a + 1]);
    data_->ctrl[a] = ctrl;
    energy += km * ctrl * std::abs(w[i]) * physics_dt_;
  }
  energy_j = energy;
  // The free joint's translational dofs take a world-frame force at the body origin, which is
  // the centre of mass here: qfrc_applied spares MuJoCo the Jacobian that xfrc_applied needs.
  for (int i = 0; i < 3; ++i) data_->qfrc_applied[ids.qvel_adr + i] = aero.force_world[i];
  // Tilt grows as cos(tilt) = R_zz shrinks; the angle itself is taken once per agent step.
  min_cos_tilt = std::min(min_cos_tilt, rotation(2, 2));
}

int Drone::TouchedWorldGeom() const {
  const int body = model_->ids().body;
  for (int i = 0; i < data_->ncon; ++i) {
    const mjContact& c = data_->contact[i];
    if (m_->geom_bodyid[c.geom1] == body) return c.geom2;
    if (m_->geom_bodyid[c.geom2] == body) return c.geom1;
  }
  return -1;
}

DroneStepResult Drone::Step() {
  Drone* self = this;
  DroneStepResult out;
  StepTogether(&self, &out, 1);
  return out;
}

void Drone::StepTogether(Drone* const* drones, DroneStepResult* results, int n) {
  if (n < 1 || n > kMaxTogether) {
    throw std::logic_error("Drone::StepTogether: 1 to kMaxTogether drones");
  }
  double min_cos_tilt[kMaxTogether];
  int steps = 0;
  for (int i = 0; i < n; ++i) {
    results[i] = DroneStepResult{};
    min_cos_tilt[i] = 1.0;
    steps = std::max(steps, drones[i]->physics_per_step_);
  }
  for (int k = 0; k < steps; ++k) {
    // The drones that fly this physics step: still within their agent step, not diverged.
    int m = 0;
    int flying[kMaxTogether];
    for (int i = 0; i < n; ++i) {
      Drone& d = *drones[i];
      if (k >= d.physics_per_step_ || d.state_.diverged) continue;
      if (!d.StateIsFinite()) {
        d.state_.diverged = true;
        continue;
      }
      flying[m++] = i;
    }
    if (m == 0) break;
    control::Cascade* cascades[kMaxTogether];
    const control::VehicleState* vehicles[kMaxTogether];
    for (int j = 0; j < m; ++j) {
      Drone& d = *drones[flying[j]];
      d.SensePhysicsStep();
      cascades[j] = &d.state_.cascade;
      vehicles[j] = &d.vehicle_;
    }
    control::Cascade::UpdateTogether(cascades, vehicles, m);
    for (int j = 0; j < m; ++j) drones[flying[j]]->SpinRotors();
    for (int j = 0; j < m; ++j) {
      const int i = flying[j];
      drones[i]->ApplyRotorForces(results[i].energy_j, min_cos_tilt[i]);
    }
    for (int j = 0; j < m; ++j) {
      const int i = flying[j];
      Drone& d = *drones[i];
      mj_step2(d.m_, d.data_);  // accelerations and the integration, with the new controls
      if (results[i].contact_geom < 0 && d.data_->ncon > 0) {
        results[i].contact_geom = d.TouchedWorldGeom();
      }
    }
  }
  for (int i = 0; i < n; ++i) {
    Drone& d = *drones[i];
    // MuJoCo's warning counters only grow: one look per agent step sees any of its steps'.
    for (int w = 0; w < mjNWARNING; ++w) {
      if (d.data_->warning[w].number > 0) d.state_.diverged = true;
    }
    if (!d.state_.diverged && !d.StateIsFinite()) d.state_.diverged = true;
    results[i].max_tilt_deg = std::acos(std::clamp(min_cos_tilt[i], -1.0, 1.0)) * kRadToDeg;
    results[i].diverged = d.state_.diverged;
  }
}

Eigen::Vector3d Drone::position() const {
  return Eigen::Vector3d(data_->qpos + model_->ids().qpos_adr);
}

Eigen::Vector3d Drone::velocity() const {
  return Eigen::Vector3d(data_->qvel + model_->ids().qvel_adr);
}

Eigen::Quaterniond Drone::attitude() const {
  const mjtNum* q = data_->qpos + model_->ids().qpos_adr + 3;
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
}

double Drone::tilt_deg() const {
  const Eigen::Matrix3d r = attitude().normalized().toRotationMatrix();
  return std::acos(std::clamp(r(2, 2), -1.0, 1.0)) * kRadToDeg;
}

void Drone::SaveData(std::vector<mjtNum>& mj) const {
  mj.resize(StepStateSize(m_));
  SaveStepState(m_, data_, mj.data());
}

void Drone::Restore(const DroneState& state, const std::vector<mjtNum>& mj) {
  state_ = state;
  LoadStepState(m_, mj.data(), data_);
  // The episode's mass and inertia draw lives in the model copy: re-apply it.
  ApplyScalesToModel();
  mj_forward(m_, data_);
  // mj_forward normalises the free joint's quaternion in qpos (a last-bit change the next
  // mj_step1 makes again: normalising twice is not normalising once) and overwrites
  // qacc_warmstart, where the next step's constraint solver starts: put the saved ones back, so
  // that a restored drone steps on bit for bit as the saved one would.
  LoadStepState(m_, mj.data(), data_);
}

}  // namespace airpilot
