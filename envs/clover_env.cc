#include "envs/clover_env.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "envs/aero_model.h"
#include "envs/frames.h"

namespace airpilot {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;
// Beyond this speed (m/s) or angular rate (rad/s) the state is treated as diverged: long before
// MuJoCo's own "huge value" check would reset the data behind our back.
constexpr double kMaxFiniteVelocity = 1e3;

control::Cascade MakeCascade(const CloverModel& model, const EnvConfig& config) {
  return control::Cascade(config.cascade, model.geometry(), model.physics_rate_hz());
}

}  // namespace

CloverEnv::CloverEnv(std::shared_ptr<const CloverModel> model, const EnvConfig& config,
                     uint64_t seed)
    : model_(std::move(model)),
      config_(config),
      spec_(core::EnvSpec::Unbounded(config.task.ObservationSize(), TaskParams::kActionSize,
                                     config.task.episode_steps)),
      task_(config.task),
      observation_set_(config.task.ObservationSetKind()),
      action_mode_(config.task.ActionModeKind()),
      reward_variant_(config.reward.VariantKind()),
      state_(MakeCascade(*model_, config), control::MotorModel(model_->rotor())) {
  const std::vector<ParamError> errors = ValidateRates(config_, model_->physics_rate_hz());
  if (!errors.empty()) {
    throw std::invalid_argument(errors.front().key + ": " + errors.front().message);
  }
  const disturbances::DisturbanceParams& dist = config_.disturbances;
  // A copy costs the whole model (textures included, megabytes): only when mass or inertia vary.
  const MassSet mass_set = config_.model.MassSetKind();
  if (mass_set != MassSet::kFile || dist.randomize_mass > 0 || dist.randomize_inertia > 0) {
    own_model_ = mj_copyModel(nullptr, model_->model());
    if (!own_model_) throw std::runtime_error("MuJoCo could not copy the model");
  }
  m_ = own_model_ ? own_model_ : model_->model();
  data_ = mj_makeData(m_);
  if (!data_) throw std::runtime_error("MuJoCo could not allocate the data");
  physics_dt_ = m_->opt.timestep;
  agent_dt_ = 1.0 / task_.agent_rate_hz;
  physics_per_agent_ = static_cast<int>(std::lround(agent_dt_ / physics_dt_));
  const int body = model_->ids().body;
  nominal_mass_ = m_->body_mass[body];
  nominal_inertia_ = Eigen::Vector3d(m_->body_inertia + 3 * body);
  if (mass_set == MassSet::kCloverCad) {
    // clover_description's "clover physics" option: 0.7 kg with the CAD inertia.
    nominal_mass_ = 0.7;
    nominal_inertia_ = {0.0347563, 0.0458929, 0.0977};
  }
  nominal_rotor_ = model_->rotor();
  use_tanh_ = task_.ActionSquashKind() == ActionSquash::kTanh;
  state_.sensors.Configure(config_.disturbances, physics_dt_);
  state_.leg.Configure(task_.settle_steps, task_.tolerance, agent_dt_);
  state_.motor_noise.Configure(config_.disturbances);
  Seed(seed);
}

CloverEnv::~CloverEnv() {
  mj_deleteData(data_);
  if (own_model_) mj_deleteModel(own_model_);
}

void CloverEnv::Seed(uint64_t seed) {
  state_.rng.Seed(seed, 0);
  state_.wind_rng.Seed(seed, 1);
  state_.sensor_rng.Seed(seed, 2);
  state_.motor_rng.Seed(seed, 3);
}

void CloverEnv::ApplyEpisodeRandomisation() {
  state_.scales = disturbances::SamplePhysicalScales(config_.disturbances, state_.rng);
  ApplyScalesToModel();
  control::RotorParams rotor = nominal_rotor_;
  rotor.motor_constant *= state_.scales.motor_constant;
  state_.motors.set_params(rotor);
}

void CloverEnv::ApplyScalesToModel() {
  if (!own_model_) return;  // shared: mass and inertia are the file's, scales are 1
  mjModel* m = own_model_;
  const int body = model_->ids().body;
  m->body_mass[body] = nominal_mass_ * state_.scales.mass;
  for (int i = 0; i < 3; ++i) {
    m->body_inertia[3 * body + i] = nominal_inertia_[i] * state_.scales.inertia;
  }
}

void CloverEnv::Reset(float* observation) {
  const CloverIds& ids = model_->ids();
  mj_resetDataKeyframe(m_, data_, ids.hover_key);
  for (int i = 0; i < 3; ++i) data_->qpos[ids.qpos_adr + i] = task_.start[i];
  for (int i = 0; i < 6; ++i) data_->qvel[ids.qvel_adr + i] = 0.0;

  ApplyEpisodeRandomisation();
  const double gravity = -m_->opt.gravity[2];
  const double hover_u = state_.motors.HoverCommand(m_->body_mass[ids.body], gravity);
  const control::RotorParams& rotor = state_.motors.params();
  const double hover_w = rotor.command_scale * hover_u + rotor.command_offset;
  state_.motors.Reset(Eigen::Vector4d::Constant(hover_w));
  const Eigen::Vector4d thrust = state_.motors.Thrust();
  for (int i = 0; i < 4; ++i) data_->ctrl[ids.actuator[i]] = thrust[i];
  mj_forward(m_, data_);

  state_.cascade.Reset();
  state_.cascade.SetHoverThrust(config_.cascade.MPC_USE_HTE ? hover_u
                                                            : config_.cascade.MPC_THR_HOVER);
  state_.wind.Reset(config_.disturbances, state_.wind_rng);
  state_.wind_velocity = state_.wind.mean();
  const disturbances::DisturbanceParams& dist = config_.disturbances;
  if (dist.noise_randomize || dist.latency_randomize) {
    // The buffer was sized for the largest latency at construction: no allocation here.
    disturbances::NoiseStds noise = dist.Noise();
    if (dist.noise_randomize) {
      const double s = state_.sensor_rng.Uniform();
      noise = {noise.position * s, noise.velocity * s, noise.attitude * s, noise.rate * s};
    }
    int latency = dist.LatencySteps(physics_dt_);
    if (dist.latency_randomize) {
      latency = std::min(latency, static_cast<int>(state_.sensor_rng.Uniform() * (latency + 1)));
    }
    state_.sensors.Configure(latency, noise);
  }
  const disturbances::Measurement truth = ReadTruth();
  state_.sensors.Reset(truth);
  state_.measurement = truth;
  state_.velocity_setpoint.setZero();
  state_.position_setpoint = Eigen::Vector3d(task_.start.data());
  state_.gains = {};
  state_.episode_step = 0;
  state_.leg_index = 0;
  state_.episode_return = 0.0;
  state_.total_energy_j = 0.0;
  state_.diverged = false;
  ++state_.episode_index;
  StartLeg(Eigen::Vector3d(task_.first_target.data()));
  info_ = StepInfo{};
  WriteObservation(observation);
}

void CloverEnv::StartLeg(const Eigen::Vector3d& target) {
  state_.leg.Begin(state_.leg_index, position(), target);
  state_.error_integral.setZero();
  state_.pe_integral = 0.0;
}

Eigen::Vector3d CloverEnv::DrawTarget() {
  // Rejection sampling keeps targets uniform in the box; a bounded number of tries keeps the
  // step time bounded when the box is nearly inside the minimum distance.
  const Eigen::Vector3d p = position();
  Eigen::Vector3d target;
  for (int attempt = 0; attempt < 64; ++attempt) {
    for (int i = 0; i < 3; ++i) {
      target[i] = state_.rng.Uniform(task_.target_box_min[i], task_.target_box_max[i]);
    }
    if ((target - p).norm() >= task_.min_target_distance) break;
  }
  return target;
}

void CloverEnv::ApplyAction(const float* action) {
  double a[3];
  for (int i = 0; i < 3; ++i) {
    a[i] = action[i];
    if (!std::isfinite(a[i])) {
      info_.flags |= kActionInvalid;
      // A non-finite gain means mid-range; a non-finite setpoint means "hold where we are".
      a[i] = action_mode_ == ActionMode::kPosition ? state_.measurement.position[i] : 0.0;
    }
  }
  const double yaw_ned = frames::EnuYawToNed(task_.yaw);
  if (action_mode_ == ActionMode::kPosition) {
    Eigen::Vector3d p;
    for (int i = 0; i < 3; ++i) {
      p[i] = std::clamp(a[i], task_.arena_min[i], task_.arena_max[i]);
      if (p[i] != a[i]) info_.flags |= kActionClipped;
    }
    state_.position_setpoint = p;
    state_.cascade.SetPositionSetpoint(frames::EnuToNed(p), yaw_ned);
    return;
  }
  for (int i = 0; i < 3; ++i) {
    const double squashed = SquashAction(a[i], use_tanh_);
    if (!use_tanh_ && squashed != a[i]) info_.flags |= kActionClipped;
    a[i] = squashed;
  }
  const disturbances::Measurement& meas = state_.measurement;
  Eigen::Vector3d v;
  if (action_mode_ == ActionMode::kGains) {
    state_.gains = {ScaleToRange(a[0], task_.kp_min, task_.kp_max),
                    ScaleToRange(a[1], task_.ki_min, task_.ki_max),
                    ScaleToRange(a[2], task_.kd_min, task_.kd_max)};
    const Eigen::Vector3d error = target() - meas.position;
    v = GainLawVelocity(state_.gains, error, -meas.velocity, state_.error_integral,
                        task_.velocity_limit);
  } else {
    v = Eigen::Vector3d(a[0], a[1], a[2]) * task_.velocity_limit;
  }
  state_.velocity_setpoint = v;
  state_.cascade.SetVelocitySetpoint(frames::EnuToNed(v), yaw_ned);
}

disturbances::Measurement CloverEnv::ReadTruth() const {
  const CloverIds& ids = model_->ids();
  const mjtNum* s = data_->sensordata;
  disturbances::Measurement m;
  m.position = Eigen::Vector3d(s + ids.sensor_position);
  const mjtNum* q = s + ids.sensor_attitude;
  m.attitude = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
  m.velocity = Eigen::Vector3d(s + ids.sensor_linear_velocity);
  m.body_rates = Eigen::Vector3d(s + ids.sensor_body_rates);
  return m;
}

bool CloverEnv::StateIsFinite() const {
  const CloverIds& ids = model_->ids();
  for (int i = 0; i < 7; ++i) {
    if (!std::isfinite(data_->qpos[ids.qpos_adr + i])) return false;
  }
  for (int i = 0; i < 6; ++i) {
    const double v = data_->qvel[ids.qvel_adr + i];
    if (!std::isfinite(v) || std::abs(v) > kMaxFiniteVelocity) return false;
  }
  return true;
}

void CloverEnv::PhysicsStep(double& energy_j, double& min_cos_tilt) {
  const CloverIds& ids = model_->ids();
  mj_step1(m_, data_);  // positions, velocities and sensors of the current state
  const disturbances::Measurement truth = ReadTruth();
  state_.wind_velocity =
      state_.wind.Update(physics_dt_, truth.position, truth.velocity, state_.wind_rng);
  state_.measurement = state_.sensors.Update(truth, state_.sensor_rng);
  const disturbances::Measurement& meas = state_.measurement;
  control::VehicleState vehicle;
  vehicle.position = frames::EnuToNed(meas.position);
  vehicle.velocity = frames::EnuToNed(meas.velocity);
  vehicle.attitude = frames::EnuFluToNedFrd(meas.attitude);
  vehicle.body_rates = frames::FluToFrd(meas.body_rates);
  const Eigen::Vector4d& u = state_.cascade.Update(vehicle);
  state_.motors.Update(u, physics_dt_);

  // mj_step1 has the body's rotation matrix already (row-major, body FLU -> world ENU).
  const Eigen::Matrix3d rotation =
      Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(data_->xmat + 9 * ids.body);
  const AeroInput aero_in{rotation, truth.velocity - state_.wind_velocity,
                          state_.motors.rot_velocity()};
  const AeroOutput aero = ComputeAero(aero_in, *model_, config_.model);
  const Eigen::Vector4d thrust =
      state_.motor_noise.Apply(state_.motors.Thrust(aero.axial_speed), state_.motor_rng);
  const Eigen::Vector4d& w = state_.motors.rot_velocity();
  const double km = state_.motors.params().moment_constant;
  for (int i = 0; i < 4; ++i) {
    const int a = ids.actuator[i];
    data_->ctrl[a] =
        std::clamp(thrust[i], m_->actuator_ctrlrange[2 * a], m_->actuator_ctrlrange[2 * a + 1]);
    energy_j += km * data_->ctrl[a] * std::abs(w[i]) * physics_dt_;
  }
  // The free joint's translational dofs take a world-frame force at the body origin, which is
  // the centre of mass here: qfrc_applied spares MuJoCo the Jacobian that xfrc_applied needs.
  for (int i = 0; i < 3; ++i) data_->qfrc_applied[ids.qvel_adr + i] = aero.force_world[i];
  // Tilt grows as cos(tilt) = R_zz shrinks; the angle itself is taken once per agent step.
  min_cos_tilt = std::min(min_cos_tilt, rotation(2, 2));
  mj_step2(m_, data_);
}

int CloverEnv::TouchedWorldGeom() const {
  const int body = model_->ids().body;
  for (int i = 0; i < data_->ncon; ++i) {
    const mjContact& c = data_->contact[i];
    if (m_->geom_bodyid[c.geom1] == body) return c.geom2;
    if (m_->geom_bodyid[c.geom2] == body) return c.geom1;
  }
  return -1;
}

void CloverEnv::SetTarget(const Eigen::Vector3d& target, float* observation) {
  ++state_.leg_index;
  StartLeg(target);
  WriteObservation(observation);
}

bool CloverEnv::OutsideArena(const Eigen::Vector3d& p) const {
  for (int i = 0; i < 3; ++i) {
    if (p[i] < task_.arena_min[i] || p[i] > task_.arena_max[i]) return true;
  }
  return false;
}

StepResult CloverEnv::Step(const float* action, float* observation) {
  // The stages of one agent step, as mj_step = mj_step1 + mj_step2: the action becomes the
  // cascade's setpoint, the drone flies the physics steps, the task judges the result, and the
  // agent gets its next observation.
  info_.flags = 0;
  ApplyAction(action);
  const double distance_before = state_.leg.distance_to_target();
  const PhysicsSummary physics = PhysicsSteps();
  const StepResult result = EvaluateTask(physics, distance_before);
  WriteObservation(observation);
  return result;
}

CloverEnv::PhysicsSummary CloverEnv::PhysicsSteps() {
  PhysicsSummary out;
  double min_cos_tilt = 1.0;
  last_contact_geom_ = -1;
  for (int k = 0; k < physics_per_agent_ && !state_.diverged; ++k) {
    if (!StateIsFinite()) {
      state_.diverged = true;
      break;
    }
    PhysicsStep(out.energy_j, min_cos_tilt);
    if (last_contact_geom_ < 0 && data_->ncon > 0) last_contact_geom_ = TouchedWorldGeom();
  }
  // MuJoCo's warning counters only grow: one look per agent step sees any of its steps'.
  for (int w = 0; w < mjNWARNING; ++w) {
    if (data_->warning[w].number > 0) state_.diverged = true;
  }
  if (!state_.diverged && !StateIsFinite()) state_.diverged = true;
  out.max_tilt_deg = std::acos(std::clamp(min_cos_tilt, -1.0, 1.0)) * kRadToDeg;
  return out;
}

StepResult CloverEnv::EvaluateTask(const PhysicsSummary& physics, double distance_before) {
  const double energy = physics.energy_j;
  const double max_tilt = physics.max_tilt_deg;
  ++state_.episode_step;
  state_.total_energy_j += energy;

  StepResult result;
  const Eigen::Vector3d p = position();
  const bool touched = last_contact_geom_ >= 0;
  const bool crashed = !state_.diverged && (touched || tilt_deg() > task_.crash_tilt);
  const bool out = !state_.diverged && OutsideArena(p);
  bool settled = false;
  if (!state_.diverged) settled = state_.leg.Update(p, max_tilt, energy);

  StepSummary summary;
  summary.distance_before = distance_before;
  summary.distance_after = state_.leg.distance_to_target();
  summary.settled = settled;
  summary.max_tilt_deg = max_tilt;
  summary.energy_j = energy;
  summary.dt = agent_dt_;
  summary.crashed = crashed;
  result.terminated = crashed || out;
  result.truncated =
      !result.terminated && (state_.diverged || state_.episode_step >= task_.episode_steps);

  bool new_leg = false;
  if (settled) {
    info_.flags |= kSettled | kLegDone;
    info_.leg = state_.leg.Finish(false);
    summary.effective_speed = info_.leg.effective_speed_mps;
    if (task_.random_targets) {
      ++state_.leg_index;
      StartLeg(DrawTarget());
      new_leg = true;
    }
  } else if ((result.terminated || result.truncated) && state_.leg.steps() > 0 &&
             !(state_.leg.Finish(false).settled)) {
    info_.flags |= kLegDone;
    info_.leg = state_.leg.Finish(crashed);
  }
  if (crashed) info_.flags |= kCrashed;
  if (out) info_.flags |= kOutOfBounds;
  if (state_.diverged) info_.flags |= kDiverged;

  result.reward = state_.diverged ? 0.0 : ComputeReward(config_.reward, reward_variant_, summary);
  state_.episode_return += result.reward;
  info_.episode_return = state_.episode_return;
  info_.episode_length = state_.episode_step;
  if (!new_leg && !state_.diverged) UpdateErrorIntegral();
  return result;
}

void CloverEnv::UpdateErrorIntegral() {
  const Eigen::Vector3d error = target() - state_.measurement.position;
  state_.error_integral += error * agent_dt_;
  const double norm = state_.error_integral.norm();
  if (norm > task_.integral_limit) state_.error_integral *= task_.integral_limit / norm;
  state_.pe_integral =
      std::min(state_.pe_integral + error.norm() * agent_dt_, task_.integral_limit);
}

void CloverEnv::WriteObservation(float* observation) const {
  const disturbances::Measurement& meas = state_.measurement;
  const Eigen::Vector3d error = target() - meas.position;
  const double pe = error.norm();
  const int n = spec_.observation_size;
  if (observation_set_ == ObservationSet::kPaper) {
    // d|e|/dt = e . de/dt / |e| with de/dt = -v for a fixed target: no finite difference noise.
    const double pe_rate = pe > 1e-9 ? -error.dot(meas.velocity) / pe : 0.0;
    observation[0] = static_cast<float>(pe);
    observation[1] = static_cast<float>(pe_rate);
    observation[2] = static_cast<float>(state_.pe_integral);
  } else {
    const Eigen::Vector3d body_z = meas.attitude.normalized() * Eigen::Vector3d::UnitZ();
    for (int i = 0; i < 3; ++i) {
      observation[i] = static_cast<float>(error[i]);
      observation[3 + i] = static_cast<float>(-meas.velocity[i]);
      observation[6 + i] = static_cast<float>(state_.error_integral[i]);
      observation[9 + i] = static_cast<float>(body_z[i]);
    }
  }
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(observation[i])) observation[i] = 0.0f;
  }
}

Eigen::Vector3d CloverEnv::position() const {
  return Eigen::Vector3d(data_->qpos + model_->ids().qpos_adr);
}

Eigen::Vector3d CloverEnv::velocity() const {
  return Eigen::Vector3d(data_->qvel + model_->ids().qvel_adr);
}

Eigen::Quaterniond CloverEnv::attitude() const {
  const mjtNum* q = data_->qpos + model_->ids().qpos_adr + 3;
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
}

double CloverEnv::tilt_deg() const {
  const Eigen::Matrix3d r = attitude().normalized().toRotationMatrix();
  return std::acos(std::clamp(r(2, 2), -1.0, 1.0)) * kRadToDeg;
}

void CloverEnv::Save(EnvSnapshot& snapshot) const {
  snapshot.state = state_;
  const int n = 1 + m_->nq + 2 * m_->nv + m_->na + m_->nu;
  snapshot.mj.resize(n);
  mjtNum* out = snapshot.mj.data();
  *out++ = data_->time;
  out = std::copy_n(data_->qpos, m_->nq, out);
  out = std::copy_n(data_->qvel, m_->nv, out);
  out = std::copy_n(data_->act, m_->na, out);
  out = std::copy_n(data_->qacc_warmstart, m_->nv, out);
  std::copy_n(data_->ctrl, m_->nu, out);
}

void CloverEnv::Restore(const EnvSnapshot& snapshot) {
  if (!snapshot.state) throw std::invalid_argument("CloverEnv::Restore: empty snapshot");
  state_ = *snapshot.state;
  const mjtNum* in = snapshot.mj.data();
  data_->time = *in++;
  std::copy_n(in, m_->nq, data_->qpos);
  in += m_->nq;
  std::copy_n(in, m_->nv, data_->qvel);
  in += m_->nv;
  std::copy_n(in, m_->na, data_->act);
  in += m_->na;
  std::copy_n(in, m_->nv, data_->qacc_warmstart);
  in += m_->nv;
  std::copy_n(in, m_->nu, data_->ctrl);
  // The episode's mass and inertia draw lives in the model copy: re-apply it.
  ApplyScalesToModel();
  mj_forward(m_, data_);
}

}  // namespace airpilot
