#include "mavlink/sitl/sitl_vehicle.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "envs/frames.h"

namespace airpilot::mavlink {
namespace {

double YawEnu(const Eigen::Quaterniond& q_enu_flu) {
  const Eigen::Vector3d forward = q_enu_flu * Eigen::Vector3d::UnitX();
  return std::atan2(forward.y(), forward.x());
}

Eigen::Vector3d Ned(const std::array<float, 3>& v) { return {v[0], v[1], v[2]}; }

bool AllFinite(const std::array<float, 3>& v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

}  // namespace

std::unique_ptr<Drone> SitlVehicle::MakeDrone(std::shared_ptr<const QuadrotorModel> model,
                                              const ModelParams& model_params,
                                              const control::CascadeParams& cascade,
                                              const disturbances::DisturbanceParams& dist) {
  const double physics_rate_hz = 1.0 / model->model()->opt.timestep;
  return std::make_unique<Drone>(std::move(model), model_params, cascade, dist, physics_rate_hz);
}

SitlVehicle::SitlVehicle(std::unique_ptr<Drone> drone, const Px4Endpoint::Params& params,
                         const Eigen::Vector3d& home, double agent_rate_hz, uint64_t seed)
    : drone_(std::move(drone)),
      endpoint_(params),
      home_(home),
      hold_(drone_->position()),
      rng_(seed, 7) {
  if (drone_->physics_steps_per_step() != 1) {
    throw std::logic_error("SitlVehicle: the drone must step one physics step (MakeDrone)");
  }
  steps_per_period_ =
      static_cast<int>(std::lround(1.0 / (agent_rate_hz * drone_->mj_model()->opt.timestep)));
  if (steps_per_period_ < 1) throw std::logic_error("SitlVehicle: agent rate above physics");
  hold_yaw_ = YawEnu(drone_->attitude());
  flown_ = endpoint_.mode();
  drone_->SetPositionSetpoint(hold_, hold_yaw_);
}

double SitlVehicle::physics_dt() const { return drone_->mj_model()->opt.timestep; }

void SitlVehicle::Handle(const Packet& p, std::vector<Frame>* out, int link) {
  const auto c = Decode<CommandLong>(p);
  if (!c || c->command != kCmdResetEpisode || c->target_system != endpoint_.sysid()) {
    endpoint_.Handle(p, time(), out, link);
    return;
  }
  Eigen::Vector3d ned(c->param1, c->param2, c->param3);
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(ned[i])) ned[i] = 0;
  }
  Eigen::Vector3d at = home_ + frames::NedToEnu(ned);
  at.z() = std::max(at.z(), home_.z());  // never below the floor
  time_offset_ += drone_->time();
  drone_->Reset(at, rng_);
  hold_ = at;
  hold_yaw_ = YawEnu(drone_->attitude());
  drone_->SetPositionSetpoint(hold_, hold_yaw_);
  CommandAck ack;
  ack.command = kCmdResetEpisode;
  ack.result = mav::kResultAccepted;
  ack.target_system = p.sysid;
  ack.target_component = p.compid;
  endpoint_.Reply(ack, out, link);
  // The new state at once, before any step: a client (`airpilot fly --sitl-reset`) starts its
  // leg from it, as the env's first observation is that of its reset.
  // With --mocap the truth first: a client that waits for the telemetry has it by then.
  if (mocap_) endpoint_.Reply(Mocap(), out, link);
  for (uint32_t id : {LocalPositionNed::kId, Attitude::kId, AttitudeQuaternion::kId}) {
    SendNow(id, out, link);
  }
}

void SitlVehicle::SendNow(uint32_t msgid, std::vector<Frame>* out, int link) {
  endpoint_.SendNow(msgid, time(), Telemetry(), out, link);
}

VehicleTelemetry SitlVehicle::Telemetry() const {
  const disturbances::Measurement& m = drone_->measurement();
  VehicleTelemetry t;
  const Eigen::Vector3d p = frames::EnuToNed(m.position - home_);
  const Eigen::Vector3d v = frames::EnuToNed(m.velocity);
  const Eigen::Quaterniond q = frames::EnuFluToNedFrd(m.attitude);
  const Eigen::Vector3d w = frames::FluToFrd(m.body_rates);
  t.position_ned = {static_cast<float>(p.x()), static_cast<float>(p.y()),
                    static_cast<float>(p.z())};
  t.velocity_ned = {static_cast<float>(v.x()), static_cast<float>(v.y()),
                    static_cast<float>(v.z())};
  t.q = {static_cast<float>(q.w()), static_cast<float>(q.x()), static_cast<float>(q.y()),
         static_cast<float>(q.z())};
  t.rates_frd = {static_cast<float>(w.x()), static_cast<float>(w.y()), static_cast<float>(w.z())};
  t.landed = m.position.z() - home_.z() < kLandedHeight && m.velocity.norm() < 0.2;
  return t;
}

Odometry SitlVehicle::Mocap() const {
  Odometry o;
  o.time_usec = static_cast<uint64_t>(std::llround(time() * 1e6));
  o.frame_id = mav::kFrameLocalNed;
  o.child_frame_id = mav::kFrameBodyFrd;
  const Eigen::Vector3d p = frames::EnuToNed(drone_->position() - home_);
  const Eigen::Vector3d v = frames::EnuToNed(drone_->velocity());
  const Eigen::Quaterniond q = frames::EnuFluToNedFrd(drone_->attitude());
  // A free joint's angular velocity (qvel[3..5]) is in the body frame: FLU.
  const Eigen::Vector3d w = frames::FluToFrd(
      Eigen::Vector3d(drone_->data()->qvel + drone_->quadrotor_model().ids().qvel_adr + 3));
  o.x = static_cast<float>(p.x());
  o.y = static_cast<float>(p.y());
  o.z = static_cast<float>(p.z());
  o.q = {static_cast<float>(q.w()), static_cast<float>(q.x()), static_cast<float>(q.y()),
         static_cast<float>(q.z())};
  o.vx = static_cast<float>(v.x());
  o.vy = static_cast<float>(v.y());
  o.vz = static_cast<float>(v.z());
  o.rollspeed = static_cast<float>(w.x());
  o.pitchspeed = static_cast<float>(w.y());
  o.yawspeed = static_cast<float>(w.z());
  // Covariances unknown (NaN first, as common.xml asks); the simulator's truth is exact.
  o.pose_covariance[0] = std::numeric_limits<float>::quiet_NaN();
  o.velocity_covariance[0] = std::numeric_limits<float>::quiet_NaN();
  o.estimator_type = mav::kEstimatorTypeMocap;
  o.quality = 100;
  return o;
}

void SitlVehicle::FlyMode() {
  const Px4Mode mode = endpoint_.mode();
  const bool armed = endpoint_.armed();
  drone_->SetMotorsCut(!armed);  // disarmed, PX4's motors stop (in the air too: it falls)
  if (!(mode == flown_) || armed != flown_armed_) {  // a new mode holds where it begins
    hold_ = drone_->position();
    hold_yaw_ = YawEnu(drone_->attitude());
    flown_ = mode;
    flown_armed_ = armed;
  }
  const auto sp = endpoint_.setpoint();
  if (armed && sp) {  // OFFBOARD
    const double yaw = std::isfinite(sp->yaw) ? frames::NedYawToEnu(sp->yaw) : hold_yaw_;
    if (AllFinite(sp->position)) {
      drone_->SetPositionSetpoint(home_ + frames::NedToEnu(Ned(sp->position)), yaw);
    } else {
      Eigen::Vector3d v = Ned(sp->velocity);
      for (int i = 0; i < 3; ++i) {
        if (!std::isfinite(v[i])) v[i] = 0;
      }
      drone_->SetVelocitySetpoint(frames::NedToEnu(v), yaw);
    }
    return;
  }
  const Eigen::Vector3d here = drone_->position();
  const bool landed = here.z() - home_.z() < kLandedHeight;
  if (armed && mode == kModeTakeoff) {
    drone_->SetPositionSetpoint({hold_.x(), hold_.y(), home_.z() + kTakeoffAltitude}, hold_yaw_);
  } else if (armed && mode == kModeRtl && (here.head<2>() - home_.head<2>()).norm() > 0.5) {
    drone_->SetPositionSetpoint({home_.x(), home_.y(), hold_.z()}, hold_yaw_);
  } else if (armed && (mode == kModeLand || mode == kModeRtl) && !landed) {
    drone_->SetVelocitySetpoint({0, 0, -kLandSpeed}, hold_yaw_);
    hold_ = {here.x(), here.y(), home_.z()};  // where it will stand once landed
  } else {
    drone_->SetPositionSetpoint(hold_, hold_yaw_);
  }
}

DroneStepResult SitlVehicle::SubStep(std::span<std::vector<Frame>* const> outs) {
  FlyMode();
  const DroneStepResult r = drone_->Step();
  if (mocap_) {  // before the step's telemetry: a client that waits for that has the truth
    const Odometry o = Mocap();
    for (size_t i = 0; i < outs.size(); ++i) endpoint_.Reply(o, outs[i], static_cast<int>(i));
  }
  endpoint_.Tick(time(), Telemetry(), outs);
  return r;
}

DroneStepResult SitlVehicle::Step(std::span<std::vector<Frame>* const> outs) {
  DroneStepResult sum;
  for (int k = 0; k < steps_per_period_; ++k) {
    const DroneStepResult r = SubStep(outs);
    sum.energy_j += r.energy_j;
    sum.max_tilt_deg = std::max(sum.max_tilt_deg, r.max_tilt_deg);
    if (sum.contact_geom < 0) sum.contact_geom = r.contact_geom;
    sum.diverged = r.diverged;
  }
  return sum;
}

}  // namespace airpilot::mavlink
