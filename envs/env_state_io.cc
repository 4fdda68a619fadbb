// DroneEnv state <-> a binary stream: what a checkpoint needs to continue a training
// run exactly where it stopped. The mjData part is the snapshot's; everything else is written
// field by field, plain values as bytes with their size (so another build's layout is refused).
#include <istream>
#include <ostream>
#include <stdexcept>

#include "common/binary_io.h"
#include "envs/drone_env.h"

namespace airpilot {

void DroneEnv::WriteState(std::ostream& stream) const {
  EnvSnapshot snapshot;
  Save(snapshot);
  const DroneEnvState& s = *snapshot.state;
  BinaryWriter out(stream);
  out.Tag("CENV");
  out.Pod(s.drone.cascade);
  out.Pod(s.drone.motors);
  out.Pod(s.drone.wind);
  s.drone.sensors.Write(out);
  out.Pod(s.drone.motor_noise);
  out.Pod(s.drone.scales);
  out.Pod(s.drone.measurement);
  out.Pod(s.task.rng);
  out.Pod(s.drone.wind_rng);
  out.Pod(s.drone.sensor_rng);
  out.Pod(s.drone.motor_rng);
  s.task.leg.Write(out);
  out.Pod(s.task.error_integral);
  out.Scalar(s.task.pe_integral);
  out.Pod(s.drone.wind_velocity);
  out.Pod(s.task.gains);
  out.Pod(s.drone.velocity_setpoint);
  out.Pod(s.drone.position_setpoint);
  out.Scalar(static_cast<int>(s.task.episode.length));
  out.Scalar(s.task.leg_index);
  out.Scalar(s.task.episode_index);
  out.Scalar(s.task.episode.episode_return);
  out.Scalar(s.task.total_energy_j);
  out.Scalar<uint8_t>(s.drone.diverged);
  out.DoubleVector(snapshot.mj);
  out.Pod(info_);
}

void DroneEnv::ReadState(std::istream& stream) {
  EnvSnapshot snapshot;
  Save(snapshot);  // sized buffers and a state to overwrite
  DroneEnvState& s = *snapshot.state;
  BinaryReader in(stream);
  in.Tag("CENV");
  in.Pod(s.drone.cascade, "env cascade");
  in.Pod(s.drone.motors, "env motors");
  in.Pod(s.drone.wind, "env wind");
  s.drone.sensors.Read(in);
  in.Pod(s.drone.motor_noise, "env motor noise");
  in.Pod(s.drone.scales, "env scales");
  in.Pod(s.drone.measurement, "env measurement");
  in.Pod(s.task.rng, "env rng");
  in.Pod(s.drone.wind_rng, "env wind rng");
  in.Pod(s.drone.sensor_rng, "env sensor rng");
  in.Pod(s.drone.motor_rng, "env motor rng");
  s.task.leg.Read(in);
  in.Pod(s.task.error_integral, "env error integral");
  s.task.pe_integral = in.Scalar<double>("env pe integral");
  in.Pod(s.drone.wind_velocity, "env wind velocity");
  in.Pod(s.task.gains, "env gains");
  in.Pod(s.drone.velocity_setpoint, "env velocity setpoint");
  in.Pod(s.drone.position_setpoint, "env position setpoint");
  s.task.episode.length = in.Scalar<int>("env episode step");
  s.task.leg_index = in.Scalar<int>("env leg index");
  s.task.episode_index = in.Scalar<int>("env episode index");
  s.task.episode.episode_return = in.Scalar<double>("env episode return");
  s.task.total_energy_j = in.Scalar<double>("env energy");
  s.drone.diverged = in.Scalar<uint8_t>("env diverged") != 0;
  const size_t mj_size = snapshot.mj.size();
  in.DoubleVector(snapshot.mj, mj_size, "env mjData");
  if (snapshot.mj.size() != mj_size) {
    throw std::runtime_error("checkpoint does not match: the env's model has another size");
  }
  in.Pod(info_, "env info");
  Restore(snapshot);
}

}  // namespace airpilot
