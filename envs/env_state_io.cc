// DroneEnv state <-> a binary stream: what a checkpoint needs to continue a training
// run exactly where it stopped. The mjData part is the snapshot's; the drone's and the task's
// state are written member by member through their own field lists (BinaryWriter::Field: no
// padding byte, and another build's list is refused by its byte count).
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
  // The drone's part and the task's, each by its own state type's field list.
  out.Tag("DRON");
  out.Field(s.drone);
  out.Tag("TASK");
  out.Field(s.task);
  out.DoubleVector(snapshot.mj);
  out.Field(info_);
}

void DroneEnv::ReadState(std::istream& stream) {
  EnvSnapshot snapshot;
  Save(snapshot);  // sized buffers and a state to overwrite
  DroneEnvState& s = *snapshot.state;
  BinaryReader in(stream);
  in.Tag("CENV");
  in.Tag("DRON");
  in.Field(s.drone, "env drone state");
  in.Tag("TASK");
  in.Field(s.task, "env task state");
  const size_t mj_size = snapshot.mj.size();
  in.DoubleVector(snapshot.mj, mj_size, "env mjData");
  if (snapshot.mj.size() != mj_size) {
    throw std::runtime_error("checkpoint does not match: the env's model has another size");
  }
  in.Field(info_, "env info");
  Restore(snapshot);
}

}  // namespace airpilot
