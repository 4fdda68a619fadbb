#include "envs/control/cascade.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "envs/control/control_math.h"
#include "envs/control/motor_model.h"
#include "tests/support/allocation_counter.h"

namespace airpilot::control {
namespace {

constexpr double kPhysicsHz = 500.0;
constexpr double kDt = 1.0 / kPhysicsHz;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

// Rigid-body quadrotor in NED/FRD with the Gazebo rotor model: enough physics to check that the
// whole cascade flies (signs, rates, saturation), not a substitute for the MuJoCo env.
struct QuadSim {
  double mass = 1.5;                                                  // kg
  Eigen::Vector3d inertia = Eigen::Vector3d(0.0172, 0.0172, 0.0306);  // kg m^2, 0.35 m box
  QuadGeometry geometry = QuadXGeometry(0.083, 0.083, -0.026);
  MotorModel motors{RotorParams{}};
  VehicleState state;

  QuadSim() {
    state.position = Eigen::Vector3d(0.0, 0.0, -2.0);
    const double u = HoverCommand();
    motors.Reset(
        Eigen::Vector4d::Constant(RotorParams{}.command_scale * u + RotorParams{}.command_offset));
  }
  double HoverCommand() const { return motors.HoverCommand(mass, kGravity); }

  void Step(const Eigen::Vector4d& u, double dt) {
    motors.Update(u, dt);
    const Eigen::Vector4d f = motors.Thrust();
    const Eigen::Vector4d drag = motors.ReactionTorque();
    Eigen::Vector3d moment = Eigen::Vector3d::Zero();
    for (int i = 0; i < 4; ++i) {
      moment += geometry.position_frd[i].cross(Eigen::Vector3d(0.0, 0.0, -f(i)));
      // A counter-clockwise rotor drags the body clockwise seen from above: +z in FRD.
      moment.z() += geometry.spin[i] * drag(i);
    }
    const Eigen::Vector3d acc = kGravity * Eigen::Vector3d::UnitZ() +
                                state.attitude * Eigen::Vector3d(0, 0, -f.sum()) / mass;
    state.velocity += acc * dt;
    state.position += state.velocity * dt;
    const Eigen::Vector3d& w = state.body_rates;
    const Eigen::Vector3d w_dot =
        (moment - w.cross(inertia.cwiseProduct(w))).cwiseQuotient(inertia);
    state.body_rates += w_dot * dt;
    const double angle = state.body_rates.norm() * dt;
    if (angle > 0.0) {
      state.attitude = state.attitude *
                       Eigen::Quaterniond(Eigen::AngleAxisd(angle, state.body_rates.normalized()));
      state.attitude.normalize();
    }
  }
};

Cascade MakeCascade(double physics_hz = kPhysicsHz, const CascadeParams& params = {}) {
  return Cascade(params, QuadXGeometry(0.083, 0.083, -0.026), physics_hz);
}

double TiltDeg(const Eigen::Quaterniond& q) {
  return std::acos(Constrain((q * Eigen::Vector3d::UnitZ()).z(), -1.0, 1.0)) * 180.0 / M_PI;
}

void Fly(Cascade& cascade, QuadSim& sim, double seconds, double* max_tilt = nullptr) {
  const int n = static_cast<int>(std::lround(seconds * kPhysicsHz));
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector4d& u = cascade.Update(sim.state);
    ASSERT_TRUE(u.allFinite());
    ASSERT_GE(u.minCoeff(), 0.0);
    ASSERT_LE(u.maxCoeff(), 1.0);
    sim.Step(u, kDt);
    if (max_tilt) *max_tilt = std::max(*max_tilt, TiltDeg(sim.state.attitude));
  }
}

TEST(CascadeTest, DividersFromRates) {
  const Cascade c = MakeCascade();
  EXPECT_EQ(c.rate_loop_divider(), 1);
  EXPECT_EQ(c.attitude_loop_divider(), 1);
  EXPECT_EQ(c.position_loop_divider(), 5);
  const Cascade k = MakeCascade(1000.0);
  EXPECT_EQ(k.rate_loop_divider(), 2);
  EXPECT_EQ(k.position_loop_divider(), 10);
}

TEST(CascadeTest, PositionLoopRunsEveryFifthCallFirstCallRunsAll) {
  Cascade c = MakeCascade();
  c.SetVelocitySetpoint(Eigen::Vector3d(1.0, 0.0, 0.0), 0.0);
  VehicleState s;
  Eigen::Vector3d last_acc = Eigen::Vector3d::Constant(kNan);
  for (int i = 0; i < 23; ++i) {
    s.velocity = Eigen::Vector3d(0.01 * i, 0.0, 0.0);  // changes every call
    c.Update(s);
    const CascadeOutputs& o = c.outputs();
    EXPECT_EQ(o.position_loop_ran, i % 5 == 0) << i;
    EXPECT_TRUE(o.attitude_loop_ran);
    EXPECT_TRUE(o.rate_loop_ran);
    if (i % 5 == 0) {
      EXPECT_NE(o.acceleration_setpoint, last_acc) << i;
    } else {
      EXPECT_EQ(o.acceleration_setpoint, last_acc) << i;  // held between position-loop runs
    }
    last_acc = o.acceleration_setpoint;
  }
  EXPECT_EQ(c.step_count(), 23);
  // Reset restarts the phase: the next call runs the position loop.
  c.Reset();
  c.Update(s);
  EXPECT_TRUE(c.outputs().position_loop_ran);
}

TEST(CascadeTest, RateLoopAtHalfThePhysicsRateHoldsMotors) {
  Cascade c = MakeCascade(1000.0);
  VehicleState s;
  Eigen::Vector4d last;
  for (int i = 0; i < 40; ++i) {
    s.body_rates = Eigen::Vector3d(0.01 * i, -0.02 * i, 0.005 * i);
    const Eigen::Vector4d u = c.Update(s);
    EXPECT_EQ(c.outputs().rate_loop_ran, i % 2 == 0);
    EXPECT_EQ(c.outputs().position_loop_ran, i % 10 == 0);
    if (i % 2 == 1) {
      EXPECT_EQ(u, last) << i;
    }
    last = u;
  }
}

TEST(CascadeTest, AtRestLevelGivesHoverThrustOnEveryMotor) {
  Cascade c = MakeCascade();
  VehicleState s;
  s.position = Eigen::Vector3d(1.0, 2.0, -3.0);
  const Eigen::Vector4d u = c.Update(s);  // after construction: hold the current position
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(u(i), 0.5, 1e-12);
  EXPECT_FALSE(c.outputs().motors_saturated);
  EXPECT_EQ(c.outputs().velocity_setpoint, Eigen::Vector3d::Zero());
}

TEST(CascadeTest, ResetHoldsCurrentPositionAndYaw) {
  Cascade c = MakeCascade();
  c.SetPositionSetpoint(Eigen::Vector3d(10, 10, -10), 1.0);
  VehicleState s;
  c.Update(s);
  EXPECT_GT(c.outputs().velocity_setpoint.norm(), 0.0);
  c.Reset();
  s.position = Eigen::Vector3d(-4.0, 3.0, -1.0);
  s.attitude = Eigen::Quaterniond(Eigen::AngleAxisd(0.8, Eigen::Vector3d::UnitZ()));
  c.Update(s);
  EXPECT_EQ(c.outputs().velocity_setpoint, Eigen::Vector3d::Zero());
  EXPECT_NEAR(c.outputs().yaw_setpoint, 0.8, 1e-12);
  // The attitude setpoint takes the held heading (the cascade keeps its sine and cosine).
  EXPECT_NEAR(YawFromQuaternion(c.outputs().attitude_setpoint), 0.8, 1e-9);
}

TEST(CascadeTest, HoversInPlace) {
  QuadSim sim;
  Cascade c = MakeCascade();
  c.SetHoverThrust(sim.HoverCommand());
  c.SetPositionSetpoint(sim.state.position, 0.0);
  Fly(c, sim, 5.0);
  EXPECT_LT((sim.state.position - Eigen::Vector3d(0, 0, -2)).norm(), 0.02);
  EXPECT_LT(TiltDeg(sim.state.attitude), 0.5);
}

TEST(CascadeTest, FliesToAPositionAndYaw) {
  QuadSim sim;
  Cascade c = MakeCascade();
  c.SetHoverThrust(sim.HoverCommand());
  const Eigen::Vector3d target(3.0, -2.0, -4.0);
  c.SetPositionSetpoint(target, 1.0);
  double max_tilt = 0.0;
  Fly(c, sim, 12.0, &max_tilt);
  EXPECT_LT((sim.state.position - target).norm(), 0.05);
  EXPECT_LT(sim.state.velocity.norm(), 0.05);
  EXPECT_NEAR(WrapPi(YawFromQuaternion(sim.state.attitude) - 1.0), 0.0, 0.02);
  EXPECT_LE(max_tilt, 46.0);
}

TEST(CascadeTest, TracksAnOffboardVelocity) {
  QuadSim sim;
  Cascade c = MakeCascade();
  c.SetHoverThrust(sim.HoverCommand());
  c.SetVelocitySetpoint(Eigen::Vector3d(1.0, 0.5, -0.3), 0.0);
  Fly(c, sim, 3.0);
  // Drag-free plant: the integrator wound up while accelerating overshoots by ~10 % and bleeds off
  // with the PI zero at Ki / Kp = 0.22 /s, as PX4 would.
  EXPECT_LT((sim.state.velocity - Eigen::Vector3d(1.0, 0.5, -0.3)).norm(), 0.15);
  Fly(c, sim, 12.0);
  EXPECT_LT((sim.state.velocity - Eigen::Vector3d(1.0, 0.5, -0.3)).norm(), 0.02);
}

TEST(CascadeTest, APositionSetpointsVelocityFeedForwardAddsToItsPTermUntilTheNextSetpoint) {
  Cascade c = MakeCascade();
  VehicleState s;
  s.position = Eigen::Vector3d(1.0, 2.0, -3.0);
  // At the setpoint: the P term is zero and the velocity setpoint is the feed-forward (once the
  // MPC_ACC_HOR_MAX slew of position mode has reached it: 1 s at rest).
  c.SetPositionSetpoint(s.position, Eigen::Vector3d(0.3, -0.2, 0.1), 0.0);
  for (int k = 0; k < 500; ++k) c.Update(s);
  EXPECT_LT((c.outputs().velocity_setpoint - Eigen::Vector3d(0.3, -0.2, 0.1)).norm(), 1e-12);
  EXPECT_FALSE(c.velocity_mode());
  // 0.5 m north of it: the P term (MPC_XY_P 0.95) adds to the feed-forward.
  Cascade d = MakeCascade();
  d.SetPositionSetpoint(s.position + Eigen::Vector3d(0.5, 0, 0), Eigen::Vector3d(0.3, 0, 0), 0.0);
  for (int k = 0; k < 500; ++k) d.Update(s);
  EXPECT_NEAR(d.outputs().velocity_setpoint.x(), 0.3 + 0.95 * 0.5, 1e-12);
  // A plain position setpoint drops the feed-forward; a non-finite one is none.
  for (const Eigen::Vector3d& ff : {Eigen::Vector3d(kNan, 0, 0), Eigen::Vector3d(0.3, 0, 0)}) {
    Cascade e = MakeCascade();
    e.SetPositionSetpoint(s.position, ff, 0.0);
    if (ff.allFinite()) e.SetPositionSetpoint(s.position, 0.0);
    for (int k = 0; k < 5; ++k) e.Update(s);
    EXPECT_EQ(e.outputs().velocity_setpoint, Eigen::Vector3d::Zero());
  }
}

TEST(CascadeTest, LargeStepSaturatesButStaysBoundedAndSettles) {
  QuadSim sim;
  Cascade c = MakeCascade();
  c.SetHoverThrust(sim.HoverCommand());
  const Eigen::Vector3d target(40.0, 30.0, -12.0);
  c.SetPositionSetpoint(target, -2.5);
  double max_tilt = 0.0;
  Fly(c, sim, 30.0, &max_tilt);
  EXPECT_LT((sim.state.position - target).norm(), 0.1);
  EXPECT_LE(max_tilt, 50.0);
  EXPECT_LE(sim.state.velocity.head<2>().norm(), 12.5);
}

TEST(CascadeTest, NonFiniteSetpointsHoldAndKeepRunning) {
  QuadSim sim;
  Cascade c = MakeCascade();
  c.SetHoverThrust(sim.HoverCommand());
  c.SetPositionSetpoint(Eigen::Vector3d(1.0, 0.0, -2.0), 0.0);
  Fly(c, sim, 1.0);
  const Eigen::Vector3d here = sim.state.position;
  // Position NaN: hold where it is now. Yaw NaN: hold the current heading.
  c.SetPositionSetpoint(Eigen::Vector3d(kNan, 0.0, 0.0), kNan);
  Fly(c, sim, 8.0);
  EXPECT_LT((sim.state.position - here).norm(), 0.5);
  EXPECT_LT(sim.state.velocity.norm(), 0.05);
  // Velocity inf: zero velocity.
  c.SetVelocitySetpoint(Eigen::Vector3d(INFINITY, 0.0, 0.0), 0.0);
  Fly(c, sim, 3.0);
  EXPECT_LT(sim.state.velocity.norm(), 0.05);
  EXPECT_TRUE(c.outputs().attitude_setpoint.coeffs().allFinite());
}

TEST(CascadeTest, NonFiniteStateNeverReachesMotors) {
  QuadSim sim;
  Cascade c = MakeCascade();
  c.SetHoverThrust(sim.HoverCommand());
  c.SetPositionSetpoint(sim.state.position, 0.0);
  Fly(c, sim, 1.0);
  VehicleState bad;
  bad.position = Eigen::Vector3d::Constant(kNan);
  bad.velocity = Eigen::Vector3d(INFINITY, kNan, -INFINITY);
  bad.attitude = Eigen::Quaterniond(kNan, kNan, 0, 0);
  bad.body_rates = Eigen::Vector3d::Constant(kNan);
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector4d& u = c.Update(bad);
    ASSERT_TRUE(u.allFinite());
    ASSERT_GE(u.minCoeff(), 0.0);
    ASSERT_LE(u.maxCoeff(), 1.0);
  }
  // A Reset with a non-finite state pending: still finite, and it recovers on good data.
  c.Reset();
  for (int i = 0; i < 10; ++i) ASSERT_TRUE(c.Update(bad).allFinite());
  Fly(c, sim, 4.0);
  EXPECT_LT(sim.state.velocity.norm(), 0.1);
}

TEST(CascadeTest, HoverThrustChangeIsContinuous) {
  QuadSim sim;
  Cascade c = MakeCascade();
  c.SetHoverThrust(sim.HoverCommand());
  EXPECT_NEAR(c.hover_thrust(), sim.HoverCommand(), 1e-15);
  c.SetPositionSetpoint(sim.state.position, 0.0);
  Fly(c, sim, 2.0);
  const double before = c.outputs().thrust_setpoint.norm();
  c.SetHoverThrust(sim.HoverCommand() + 0.1);
  Fly(c, sim, 5 * kDt);  // one position-loop run
  EXPECT_NEAR(c.outputs().thrust_setpoint.norm(), before, 5e-3);
  c.SetHoverThrust(kNan);  // ignored
  EXPECT_NEAR(c.hover_thrust(), sim.HoverCommand() + 0.1, 1e-15);
}

TEST(CascadeTest, CopyContinuesBitwiseIdentically) {
  QuadSim sim;
  Cascade c = MakeCascade();
  c.SetHoverThrust(sim.HoverCommand());
  c.SetPositionSetpoint(Eigen::Vector3d(2.0, 1.0, -3.0), 0.7);
  Fly(c, sim, 1.234);  // mid position-loop phase, mid manoeuvre
  Cascade copy = c;
  QuadSim sim_copy = sim;
  for (int i = 0; i < 1500; ++i) {
    if (i == 700) {
      c.SetVelocitySetpoint(Eigen::Vector3d(-1.0, 0.0, 0.2), 0.0);
      copy.SetVelocitySetpoint(Eigen::Vector3d(-1.0, 0.0, 0.2), 0.0);
    }
    const Eigen::Vector4d u = c.Update(sim.state);
    const Eigen::Vector4d v = copy.Update(sim_copy.state);
    ASSERT_EQ(std::memcmp(u.data(), v.data(), sizeof(double) * 4), 0) << "step " << i;
    sim.Step(u, kDt);
    sim_copy.Step(v, kDt);
  }
  EXPECT_EQ(c.outputs().rate_setpoint, copy.outputs().rate_setpoint);
  EXPECT_EQ(c.velocity_control().integral(), copy.velocity_control().integral());
  EXPECT_EQ(c.rate_control().integral(), copy.rate_control().integral());
}

TEST(CascadeTest, UpdateTogetherComputesWhatEachUpdateWould) {
  // Three cascades with other setpoints, modes and loop rates: stepped together, stage by stage,
  // each must give what it gives alone, to the bit.
  CascadeParams slow_rate;
  slow_rate.rate_loop_hz = 250.0;
  slow_rate.attitude_loop_hz = 250.0;
  std::vector<Cascade> alone = {MakeCascade(), MakeCascade(kPhysicsHz, slow_rate), MakeCascade()};
  std::vector<QuadSim> sims(3);
  alone[0].SetPositionSetpoint(Eigen::Vector3d(2.0, 1.0, -3.0), 0.7);
  alone[1].SetPositionSetpoint(Eigen::Vector3d(-1.0, 0.5, -2.5), -2.0);
  alone[2].SetVelocitySetpoint(Eigen::Vector3d(0.8, -0.4, 0.3), 1.5);
  for (int i = 0; i < 3; ++i) alone[i].SetHoverThrust(sims[i].HoverCommand());
  std::vector<Cascade> together = alone;
  std::vector<QuadSim> sims_together = sims;
  for (int step = 0; step < 1200; ++step) {
    Cascade* cascades[3] = {&together[0], &together[1], &together[2]};
    const VehicleState* states[3] = {&sims_together[0].state, &sims_together[1].state,
                                     &sims_together[2].state};
    Cascade::UpdateTogether(cascades, states, 3);
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector4d u = alone[i].Update(sims[i].state);
      const Eigen::Vector4d& v = together[i].outputs().motors;
      ASSERT_EQ(std::memcmp(u.data(), v.data(), sizeof(double) * 4), 0)
          << "cascade " << i << ", step " << step;
      sims[i].Step(u, kDt);
      sims_together[i].Step(v, kDt);
    }
  }
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(alone[i].step_count(), together[i].step_count());
    EXPECT_EQ(alone[i].outputs().rate_setpoint, together[i].outputs().rate_setpoint);
    EXPECT_EQ(alone[i].outputs().torque_setpoint, together[i].outputs().torque_setpoint);
    EXPECT_EQ(alone[i].velocity_control().integral(), together[i].velocity_control().integral());
    EXPECT_EQ(alone[i].rate_control().integral(), together[i].rate_control().integral());
  }
  // The flights went somewhere: the comparison above is not between three idle hovers.
  EXPECT_GT((sims[0].state.position - Eigen::Vector3d(0.0, 0.0, -2.0)).norm(), 0.5);
  EXPECT_GT(sims[2].state.velocity.norm(), 0.3);
}

// The allocator's saturation reaches the rate loop: on every rate-loop run, an axis the previous
// allocation flagged (achieved below asked: positive) must not integrate further in that
// direction (the rate loop's own test holds that the other direction stays free). A tumble to
// stop and a half-turn of yaw saturate the motors for many runs.
TEST(CascadeTest, SaturatedAxesDoNotWindTheRateIntegratorUp) {
  QuadSim sim;
  Cascade c = MakeCascade();
  c.SetHoverThrust(sim.HoverCommand());
  c.SetPositionSetpoint(sim.state.position, 3.0);
  sim.state.body_rates = Eigen::Vector3d(6.0, -4.0, 0.0);
  int flagged = 0;
  for (int step = 0; step < 1000; ++step) {
    const std::array<bool, 3> positive = c.control_allocation().saturation_positive();
    const std::array<bool, 3> negative = c.control_allocation().saturation_negative();
    const Eigen::Vector3d before = c.rate_control().integral();
    const Eigen::Vector4d u = c.Update(sim.state);
    ASSERT_TRUE(c.outputs().rate_loop_ran);
    const Eigen::Vector3d after = c.rate_control().integral();
    for (int j = 0; j < 3; ++j) {
      if (positive[j]) EXPECT_LE(after(j), before(j)) << "step " << step << ", axis " << j;
      if (negative[j]) EXPECT_GE(after(j), before(j)) << "step " << step << ", axis " << j;
      if (positive[j] || negative[j]) ++flagged;
    }
    sim.Step(u, kDt);
  }
  EXPECT_GT(flagged, 50);
  // The flight went on: the vehicle turned towards the heading asked.
  EXPECT_GT(std::fabs(YawFromQuaternion(sim.state.attitude)), 1.0);
}

TEST(CascadeTest, UpdateDoesNotAllocate) {
  QuadSim sim;
  Cascade c = MakeCascade();
  c.SetHoverThrust(sim.HoverCommand());
  c.SetPositionSetpoint(Eigen::Vector3d(5.0, -3.0, -6.0), 1.0);
  // The counter works: a vector of 1000 doubles is on the heap.
  {
    testing::AllocationCounter probe_allocations;
    std::vector<double> probe(1000, 1.0);
    volatile double sink = probe[999];
    (void)sink;
    ASSERT_GE(probe_allocations.count(), 1);
  }
  testing::AllocationCounter allocations;
  for (int i = 0; i < 2000; ++i) sim.Step(c.Update(sim.state), kDt);
  c.Reset();
  c.SetVelocitySetpoint(Eigen::Vector3d(1, 0, 0), 0.0);
  for (int i = 0; i < 100; ++i) sim.Step(c.Update(sim.state), kDt);
  Cascade copy = c;
  copy.Update(sim.state);
  EXPECT_EQ(allocations.count(), 0);
}

}  // namespace
}  // namespace airpilot::control
