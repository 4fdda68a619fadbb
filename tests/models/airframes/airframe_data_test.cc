// The shipped airframe MJCFs as data, in bare MuJoCo: each compiles on its own and with its scene,
// and carries the numbers of the model and airframe files its README cites (mass and inertia of
// the links lumped, rotor sites, spins as yaw gears, thrust range, the hover keyframe). That the
// MJCF agrees with its airframe.toml is the loader's check (experiments/config/airframe_loader.h).
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <array>
#include <cmath>
#include <memory>
#include <ostream>
#include <string>

namespace airpilot {
namespace {

std::string Folder(const std::string& name) {
  return std::string(AIRPILOT_SOURCE_DIR) + "/models/airframes/" + name;
}

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;

ModelPtr Compile(const std::string& path) {
  char error[1024] = "";
  ModelPtr m(mj_loadXML(path.c_str(), nullptr, error, sizeof(error)));
  EXPECT_TRUE(m) << path << ": " << error;
  return m;
}

// What the sources give (each folder's README.md): total mass, principal inertia of the lumped
// body, rotor positions (FLU, from the source's base origin), how far that origin lies below the
// lumped centre of mass, the rotor constants.
struct Source {
  std::string name;  // folder, MJCF file stem and body name
  double mass;
  std::array<double, 3> inertia;
  std::array<std::array<double, 3>, 4> rotor;
  double com_z;
  double motor_constant, moment_constant, max_rot_velocity;
};

void PrintTo(const Source& s, std::ostream* os) { *os << s.name; }

constexpr double kX500Rotor = 0.016076923076923075;  // model.sdf rotor_i <mass>

const Source kSources[] = {
    // clover_description's 1.5 kg with the box inertia.
    {"clover4",
     1.5,
     {0.017706, 0.017706, 0.031506},
     {{{0.083, -0.083, 0.026},
       {-0.083, 0.083, 0.026},
       {0.083, 0.083, 0.026},
       {-0.083, -0.083, 0.026}}},
     0.0,
     8.54858e-6,
     0.06,
     1100.0},
    // model.sdf: base_link 2.0 kg, four rotor links at z 0.06.
    {"x500",
     2.0 + 4 * kX500Rotor,
     {0.0238909, 0.0238909, 0.0440000},
     {{{0.174, -0.174, 0.06}, {-0.174, 0.174, 0.06}, {0.174, 0.174, 0.06}, {-0.174, -0.174, 0.06}}},
     4 * kX500Rotor * 0.06 / (2.0 + 4 * kX500Rotor),
     8.54858e-6,
     0.016,
     1000.0},
    // iris.sdf.jinja: base_link 1.5, /imu_link 0.015, gps0 0.01, four rotors of 0.005 at z 0.023.
    {"iris",
     1.545,
     {0.0305798, 0.0300338, 0.0575532},
     {{{0.13, -0.22, 0.023}, {-0.13, 0.2, 0.023}, {0.13, 0.22, 0.023}, {-0.13, -0.2, 0.023}}},
     4 * 0.005 * 0.023 / 1.545,
     5.84e-6,
     0.06,
     1100.0},
};

// PX4 quad X: rotors 1 and 2 counter-clockwise (+1), 3 and 4 clockwise, in every source.
constexpr std::array<int, 4> kSpin = {1, 1, -1, -1};

class AirframeDataTest : public ::testing::TestWithParam<Source> {};

TEST_P(AirframeDataTest, MjcfCarriesTheSourcesNumbers) {
  const Source& src = GetParam();
  const ModelPtr drone = Compile(Folder(src.name) + "/" + src.name + ".xml");
  const ModelPtr scene = Compile(Folder(src.name) + "/scene.xml");
  ASSERT_TRUE(drone && scene);
  for (const mjModel* m : {drone.get(), scene.get()}) {
    EXPECT_DOUBLE_EQ(m->opt.timestep, 0.002);
    EXPECT_EQ(m->nnumeric, 0) << "rotor constants live in airframe.toml, not in <custom>";
  }
  const mjModel* m = drone.get();
  const int body = mj_name2id(m, mjOBJ_BODY, src.name.c_str());
  ASSERT_GE(body, 0);
  EXPECT_EQ(m->nbody, 2) << "one rigid body beside the world";
  EXPECT_EQ(m->njnt, 1);
  EXPECT_EQ(m->jnt_type[0], mjJNT_FREE);
  EXPECT_GE(mj_name2id(m, mjOBJ_SITE, "imu"), 0);
  EXPECT_GE(mj_name2id(m, mjOBJ_CAMERA, "onboard"), 0);

  // The sum of the source's links, about their common centre of mass, which is the body origin
  // (the env applies drag there) and where the sensors sit.
  EXPECT_NEAR(m->body_mass[body], src.mass, 1e-6);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(m->body_inertia[3 * body + i], src.inertia[i], 1e-7) << i;
    EXPECT_NEAR(m->body_ipos[3 * body + i], 0.0, 1e-12) << i;
    EXPECT_NEAR(m->site_pos[3 * mj_name2id(m, mjOBJ_SITE, "imu") + i], 0.0, 1e-12) << i;
  }
  EXPECT_NEAR(std::abs(m->body_iquat[4 * body]), 1.0, 1e-12) << "principal axes are the body's";

  const int key = mj_name2id(m, mjOBJ_KEY, "hover");
  ASSERT_GE(key, 0);
  const double max_thrust = src.motor_constant * src.max_rot_velocity * src.max_rot_velocity;
  for (int i = 0; i < 4; ++i) {
    const std::string rotor = "rotor" + std::to_string(i + 1);
    const int site = mj_name2id(m, mjOBJ_SITE, rotor.c_str());
    const int act = mj_name2id(m, mjOBJ_ACTUATOR, rotor.c_str());
    ASSERT_GE(site, 0) << rotor;
    ASSERT_GE(act, 0) << rotor;
    EXPECT_EQ(m->actuator_trnid[2 * act], site);
    for (int k = 0; k < 3; ++k) {
      const double expected = src.rotor[i][k] - (k == 2 ? src.com_z : 0.0);
      EXPECT_NEAR(m->site_pos[3 * site + k], expected, 2e-5) << rotor << " axis " << k;
    }
    // Thrust along the rotor axis, yaw reaction opposite to the spin.
    const mjtNum* gear = m->actuator_gear + 6 * act;
    EXPECT_EQ(gear[2], 1.0);
    EXPECT_NEAR(gear[5], -kSpin[i] * src.moment_constant, 1e-12) << rotor;
    EXPECT_NEAR(m->actuator_ctrlrange[2 * act + 1], max_thrust, 2e-4) << rotor;
    EXPECT_NEAR(m->key_ctrl[key * m->nu + act], m->body_mass[body] * -m->opt.gravity[2] / 4, 1e-8);
  }
}

// The hover keyframe holds in bare MuJoCo: m g / 4 per rotor and no yaw torque left over.
TEST_P(AirframeDataTest, HoverKeyframeHoldsInBareMujoco) {
  const ModelPtr m = Compile(Folder(GetParam().name) + "/scene.xml");
  ASSERT_TRUE(m);
  mjData* d = mj_makeData(m.get());
  mj_resetDataKeyframe(m.get(), d, mj_name2id(m.get(), mjOBJ_KEY, "hover"));
  const double z = d->qpos[2];
  for (int i = 0; i < 2500; ++i) mj_step(m.get(), d);  // 5 s
  EXPECT_NEAR(d->qpos[2], z, 1e-6);
  EXPECT_NEAR(d->qpos[0], 0.0, 1e-6);
  EXPECT_NEAR(d->qpos[1], 0.0, 1e-6);
  EXPECT_NEAR(d->qpos[3], 1.0, 1e-9) << "no rotation";
  EXPECT_EQ(d->ncon, 0);
  mj_deleteData(d);
}

INSTANTIATE_TEST_SUITE_P(Shipped, AirframeDataTest, ::testing::ValuesIn(kSources),
                         [](const ::testing::TestParamInfo<Source>& info) {
                           return info.param.name;
                         });

}  // namespace
}  // namespace airpilot
