// SamplePhysicalScales: DisturbanceParams' randomize_* half-widths + Rng -> per-episode factors
// the env multiplies into the model's mass, inertia and rotor thrust coefficient.
#pragma once

#include "common/rng.h"
#include "envs/disturbances/disturbance_params.h"

namespace airpilot::disturbances {

// Dimensionless multipliers on the nominal values; 1 = nominal.
struct PhysicalScales {
  double mass = 1.0;
  // One factor for the whole inertia tensor: scaling the axes independently could break the
  // triangle inequality (Izz <= Ixx + Iyy) of a flat quadrotor, which MuJoCo rejects.
  double inertia = 1.0;
  // One factor for every rotor's thrust coefficient (CA_ROTOR_CT and the model's gear):
  // per-rotor mismatch is a different experiment, and motor_noise covers rotor-to-rotor scatter.
  double motor_constant = 1.0;

  // Every member, for checkpoints (common/binary_io.h Field): list each member added.
  template <typename Self, typename Visit>
  static void Fields(Self& s, Visit&& visit) {
    visit(s.mass, s.inertia, s.motor_constant);
  }
};

// Each factor ~ U[1 - w, 1 + w]. Always draws three uniforms (mass, inertia, motor constant, in
// that order), even for w = 0, so that switching one randomisation on leaves the others' draws as
// they were.
PhysicalScales SamplePhysicalScales(const DisturbanceParams& params, Rng& rng);

}  // namespace airpilot::disturbances
