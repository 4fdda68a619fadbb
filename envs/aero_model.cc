#include "envs/aero_model.h"

namespace airpilot {

AeroOutput ComputeAero(const AeroInput& in, const QuadrotorModel& model,
                       const ModelParams& params) {
  AeroOutput out;
  const Eigen::Vector3d v_body = in.rotation.transpose() * in.air_velocity;
  Eigen::Vector3d force_body = Eigen::Vector3d::Zero();
  if (params.body_drag) {
    force_body -= model.body_drag().cwiseProduct(v_body.cwiseProduct(v_body.cwiseAbs()));
  }
  if (params.rotor_drag) {
    // Gazebo's rotor model: each spinning rotor resists in-plane airspeed by |w| * c * v_perp.
    const Eigen::Vector3d v_perp(v_body.x(), v_body.y(), 0.0);
    force_body -= in.rot_velocity.cwiseAbs().sum() * model.rotor_drag_coefficient() * v_perp;
  }
  out.force_world = in.rotation * force_body;
  if (params.axial_thrust_loss) out.axial_speed.setConstant(v_body.z());
  return out;
}

}  // namespace airpilot
