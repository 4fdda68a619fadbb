// ControlAllocation: normalised torque (FRD) + collective thrust -> quad-X motor commands in
// [0, 1] (PX4 motor order) via PX4's normalised pseudo-inverse and sequential desaturation
// (MC_AIRMODE = 0), reporting per-axis saturation back to the rate controller.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

namespace airpilot::control {

// Rotor layout in PX4's convention (PX4 motor order: 1 front-right, 2 rear-left, 3 front-left,
// 4 rear-right for quad X).
struct QuadGeometry {
  std::array<Eigen::Vector3d, 4> position_frd;  // m, from the centre of mass
  std::array<int, 4> spin;  // +1 counter-clockwise seen from above, -1 clockwise
};

// PX4's quad X: rotors at (+-half_x, +-half_y, z) m in FRD, 1 and 2 counter-clockwise, 3 and 4
// clockwise, so that the two rotors spinning the same way sit on a diagonal.
QuadGeometry QuadXGeometry(double half_x, double half_y, double z = 0.0);

// Control axes of the allocation, in this order: roll, pitch, yaw torque (FRD), thrust along
// body z (FRD, negative lifts).
enum ControlAxis { kRoll = 0, kPitch = 1, kYaw = 2, kThrustZ = 3 };

class ControlAllocation {
 public:
  // ct: rotor thrust coefficient (CA_ROTOR_CT); km: moment coefficient magnitude (CA_ROTOR_KM).
  // Effectiveness column of rotor i: thrust = ct * axis, moment = ct (p_i x axis) - ct km spin_i
  // axis, axis = (0, 0, -1) FRD. The mix is its pseudo-inverse with PX4's multirotor
  // normalisation: roll and pitch share one scale, yaw its own, thrust the mean rotor thrust, so
  // that a normalised command of 1 is the authority of the vehicle on that axis.
  ControlAllocation(const QuadGeometry& geometry, double ct, double km);

  // Clears the last result (motors zero, no saturation).
  void Reset();

  // torque_sp: normalised roll, pitch, yaw (FRD); thrust_z_sp: normalised, negative lifts
  // (-1 = all rotors at 1). Thrust is reduced (never raised) first, then roll and pitch, to keep
  // the motors in [0, 1]; yaw is mixed last with 15 % headroom above the top and gives way first;
  // the result is clipped to [0, 1]. Non-finite inputs count as zero.
  const Eigen::Vector4d& Allocate(const Eigen::Vector3d& torque_sp, double thrust_z_sp);

  const Eigen::Vector4d& motors() const { return motors_; }
  // Control (roll, pitch, yaw, thrust_z) the motors produce, in the normalised units of the input.
  const Eigen::Vector4d& allocated() const { return allocated_; }
  // Saturation per torque axis: positive where the achieved torque is below the asked one.
  const std::array<bool, 3>& saturation_positive() const { return saturation_positive_; }
  const std::array<bool, 3>& saturation_negative() const { return saturation_negative_; }
  bool torque_achieved() const { return torque_achieved_; }
  bool thrust_achieved() const { return thrust_achieved_; }
  // True when the motors do not produce the asked torque or thrust.
  bool saturated() const;

  // Normalised control that motor commands produce: scale .* (effectiveness * motors).
  Eigen::Vector4d ControlFromMotors(const Eigen::Vector4d& motors) const;

  // Rows roll, pitch, yaw moment and thrust z (physical, CA_ROTOR_CT units); column per rotor.
  const Eigen::Matrix4d& effectiveness() const { return effectiveness_; }
  // Normalised mix: motors = mix * control.
  const Eigen::Matrix4d& mix() const { return mix_; }
  const Eigen::Vector4d& scale() const { return scale_; }

  // Every member, for checkpoints (common/binary_io.h Field): list each member added.
  template <typename Self, typename Visit>
  static void Fields(Self& s, Visit&& visit) {
    visit(s.effectiveness_, s.mix_, s.scale_, s.motors_, s.allocated_, s.saturation_positive_,
          s.saturation_negative_, s.torque_achieved_, s.thrust_achieved_);
  }

 private:
  // Clips to [0, 1] and records what was achieved and which torque directions saturated.
  const Eigen::Vector4d& Finish(const Eigen::Vector4d& c, const Eigen::Vector4d& u);
  // Moves u along the column v by PX4's two-pass gain; with reduce_only, only a positive gain
  // (which lowers thrust for the thrust column) is applied.
  void Desaturate(Eigen::Vector4d& u, const Eigen::Vector4d& v, const Eigen::Vector4d& u_max,
                  bool reduce_only) const;

  Eigen::Matrix4d effectiveness_;
  Eigen::Matrix4d mix_;
  Eigen::Vector4d scale_;

  Eigen::Vector4d motors_ = Eigen::Vector4d::Zero();
  Eigen::Vector4d allocated_ = Eigen::Vector4d::Zero();
  std::array<bool, 3> saturation_positive_ = {false, false, false};
  std::array<bool, 3> saturation_negative_ = {false, false, false};
  bool torque_achieved_ = true;
  bool thrust_achieved_ = true;
};

}  // namespace airpilot::control
