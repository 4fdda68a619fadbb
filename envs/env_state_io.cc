// CloverEnv state <-> a binary stream: what a checkpoint needs to continue a training
// run exactly where it stopped. The mjData part is the snapshot's; everything else is written
// field by field, plain values as bytes with their size (so another build's layout is refused).
#include <istream>
#include <ostream>
#include <stdexcept>

#include "common/binary_io.h"
#include "envs/clover_env.h"

namespace airpilot {

void CloverEnv::WriteState(std::ostream& stream) const {
  EnvSnapshot snapshot;
  Save(snapshot);
  const CloverEnvState& s = *snapshot.state;
  BinaryWriter out(stream);
  out.Tag("CENV");
  out.Pod(s.cascade);
  out.Pod(s.motors);
  out.Pod(s.wind);
  s.sensors.Write(out);
  out.Pod(s.motor_noise);
  out.Pod(s.scales);
  out.Pod(s.measurement);
  out.Pod(s.rng);
  out.Pod(s.wind_rng);
  out.Pod(s.sensor_rng);
  out.Pod(s.motor_rng);
  s.leg.Write(out);
  out.Pod(s.error_integral);
  out.Scalar(s.pe_integral);
  out.Pod(s.wind_velocity);
  out.Pod(s.gains);
  out.Pod(s.velocity_setpoint);
  out.Pod(s.position_setpoint);
  out.Scalar(s.episode_step);
  out.Scalar(s.leg_index);
  out.Scalar(s.episode_index);
  out.Scalar(s.episode_return);
  out.Scalar(s.total_energy_j);
  out.Scalar<uint8_t>(s.diverged);
  out.DoubleVector(snapshot.mj);
  out.Pod(info_);
}

void CloverEnv::ReadState(std::istream& stream) {
  EnvSnapshot snapshot;
  Save(snapshot);  // sized buffers and a state to overwrite
  CloverEnvState& s = *snapshot.state;
  BinaryReader in(stream);
  in.Tag("CENV");
  in.Pod(s.cascade, "env cascade");
  in.Pod(s.motors, "env motors");
  in.Pod(s.wind, "env wind");
  s.sensors.Read(in);
  in.Pod(s.motor_noise, "env motor noise");
  in.Pod(s.scales, "env scales");
  in.Pod(s.measurement, "env measurement");
  in.Pod(s.rng, "env rng");
  in.Pod(s.wind_rng, "env wind rng");
  in.Pod(s.sensor_rng, "env sensor rng");
  in.Pod(s.motor_rng, "env motor rng");
  s.leg.Read(in);
  in.Pod(s.error_integral, "env error integral");
  s.pe_integral = in.Scalar<double>("env pe integral");
  in.Pod(s.wind_velocity, "env wind velocity");
  in.Pod(s.gains, "env gains");
  in.Pod(s.velocity_setpoint, "env velocity setpoint");
  in.Pod(s.position_setpoint, "env position setpoint");
  s.episode_step = in.Scalar<int>("env episode step");
  s.leg_index = in.Scalar<int>("env leg index");
  s.episode_index = in.Scalar<int>("env episode index");
  s.episode_return = in.Scalar<double>("env episode return");
  s.total_energy_j = in.Scalar<double>("env energy");
  s.diverged = in.Scalar<uint8_t>("env diverged") != 0;
  const size_t mj_size = snapshot.mj.size();
  in.DoubleVector(snapshot.mj, mj_size, "env mjData");
  if (snapshot.mj.size() != mj_size) {
    throw std::runtime_error("checkpoint does not match: the env's model has another size");
  }
  in.Pod(info_, "env info");
  Restore(snapshot);
}

}  // namespace airpilot
