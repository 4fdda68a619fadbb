// Microbenchmarks: one update of each control law, the motor model, and a full Cascade::Update
// (one physics step at 500 Hz with the default loop rates). Inputs vary slightly per iteration
// so that the work cannot be hoisted out of the loop.
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "envs/control/acceleration_to_thrust.h"
#include "envs/control/attitude_control.h"
#include "envs/control/cascade.h"
#include "envs/control/cascade_params.h"
#include "envs/control/control_allocation.h"
#include "envs/control/motor_model.h"
#include "envs/control/position_control.h"
#include "envs/control/rate_control.h"
#include "envs/control/velocity_control.h"

namespace airpilot::control {
namespace {

constexpr double kPhysicsHz = 500.0;

// Small deterministic wiggle in [-1, 1].
double Wiggle(int64_t i) { return static_cast<double>((i * 7919) % 2001 - 1000) * 1e-3; }

void BM_PositionControl(benchmark::State& state) {
  const CascadeParams params;
  PositionControl law(params);
  int64_t i = 0;
  for (auto _ : state) {
    const Eigen::Vector3d pos(Wiggle(i), Wiggle(i + 1), -1.5 + 0.1 * Wiggle(i + 2));
    benchmark::DoNotOptimize(law.Update(Eigen::Vector3d(5.0, 5.0, -1.5), Eigen::Vector3d::Zero(),
                                        pos, Eigen::Vector3d::Zero(), 0.01));
    ++i;
  }
}
BENCHMARK(BM_PositionControl);

void BM_VelocityControl(benchmark::State& state) {
  const CascadeParams params;
  VelocityControl law(params);
  const AccelerationToThrust to_thrust(params);
  int64_t i = 0;
  for (auto _ : state) {
    const Eigen::Vector3d vel(Wiggle(i), Wiggle(i + 1), 0.1 * Wiggle(i + 2));
    benchmark::DoNotOptimize(law.Update(Eigen::Vector3d(1.0, 0.5, 0.0), vel, 0.01, to_thrust));
    ++i;
  }
}
BENCHMARK(BM_VelocityControl);

void BM_AccelerationToThrustAndAttitude(benchmark::State& state) {
  const CascadeParams params;
  const AccelerationToThrust law(params);
  int64_t i = 0;
  for (auto _ : state) {
    const Eigen::Vector3d acc(3.0 * Wiggle(i), 3.0 * Wiggle(i + 1), Wiggle(i + 2));
    const Eigen::Vector3d thrust = law.Saturate(law.Convert(acc));
    benchmark::DoNotOptimize(ThrustToAttitude(thrust, 0.3 * Wiggle(i + 3)));
    ++i;
  }
}
BENCHMARK(BM_AccelerationToThrustAndAttitude);

void BM_AttitudeControl(benchmark::State& state) {
  const CascadeParams params;
  const AttitudeControl law(params);
  const Eigen::Quaterniond q_sp(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()));
  int64_t i = 0;
  for (auto _ : state) {
    const Eigen::Quaterniond q(Eigen::AngleAxisd(0.2 * Wiggle(i), Eigen::Vector3d::UnitZ()));
    benchmark::DoNotOptimize(law.Update(q, q_sp, 0.0));
    ++i;
  }
}
BENCHMARK(BM_AttitudeControl);

void BM_RateControl(benchmark::State& state) {
  const CascadeParams params;
  RateControl law(params);
  int64_t i = 0;
  for (auto _ : state) {
    const Eigen::Vector3d rate(Wiggle(i), Wiggle(i + 1), Wiggle(i + 2));
    benchmark::DoNotOptimize(law.Update(rate, Eigen::Vector3d(0.5, -0.2, 0.1), 1.0 / kPhysicsHz));
    ++i;
  }
}
BENCHMARK(BM_RateControl);

void BM_ControlAllocation(benchmark::State& state) {
  const CascadeParams params;
  ControlAllocation law(QuadXGeometry(0.083, 0.083), params.CA_ROTOR_CT, params.CA_ROTOR_KM);
  int64_t i = 0;
  for (auto _ : state) {
    // Large enough now and then to exercise the desaturation.
    const Eigen::Vector3d torque(0.6 * Wiggle(i), 0.6 * Wiggle(i + 1), 0.6 * Wiggle(i + 2));
    benchmark::DoNotOptimize(law.Allocate(torque, -0.6));
    ++i;
  }
}
BENCHMARK(BM_ControlAllocation);

void BM_MotorModel(benchmark::State& state) {
  MotorModel motors{RotorParams{}};
  motors.Reset(Eigen::Vector4d::Constant(650.0));
  int64_t i = 0;
  for (auto _ : state) {
    const Eigen::Vector4d u = Eigen::Vector4d::Constant(0.55 + 0.1 * Wiggle(i));
    motors.Update(u, 1.0 / kPhysicsHz);
    benchmark::DoNotOptimize(motors.Thrust());
    ++i;
  }
}
BENCHMARK(BM_MotorModel);

// One physics step; every 5th call also runs the position loop, as in the env.
void BM_CascadeUpdate(benchmark::State& state) {
  const CascadeParams params;
  Cascade cascade(params, QuadXGeometry(0.083, 0.083, -0.026), kPhysicsHz);
  cascade.SetPositionSetpoint(Eigen::Vector3d(5.0, 5.0, -1.5), 0.0);
  VehicleState vs;
  vs.position = Eigen::Vector3d(0.0, 0.0, -1.0);
  int64_t i = 0;
  for (auto _ : state) {
    vs.velocity = Eigen::Vector3d(0.1 * Wiggle(i), 0.1 * Wiggle(i + 1), 0.0);
    vs.body_rates = Eigen::Vector3d(0.1 * Wiggle(i + 2), 0.1 * Wiggle(i + 3), 0.0);
    benchmark::DoNotOptimize(cascade.Update(vs));
    ++i;
  }
}
BENCHMARK(BM_CascadeUpdate);

}  // namespace
}  // namespace airpilot::control
