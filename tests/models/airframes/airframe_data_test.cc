// The shipped airframe folders as data, with bare MuJoCo and the TOML reader only: each MJCF
// compiles on its own, agrees with its airframe.toml (names, spins, yaw gears, hover keyframe)
// and carries the numbers of the PX4 model and airframe files its README cites.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <toml++/toml.h>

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

double Number(const toml::node_view<const toml::node>& node) {
  const std::optional<double> v = node.value<double>();
  EXPECT_TRUE(v.has_value());
  return v.value_or(NAN);
}

// What the PX4 files give (README.md of each folder): total mass, principal inertia of the lumped
// body, rotor positions (SDF, FLU, relative to the SDF's base_link origin), the SDF's base_link
// origin below the lumped centre of mass.
struct Source {
  std::string name;
  double mass;
  std::array<double, 3> inertia;
  std::array<std::array<double, 3>, 4> rotor;
  double com_z;
};

const Source kSources[] = {
    // clover_description's 1.5 kg with the box inertia (clover4/README.md).
    {"clover4",
     1.5,
     {0.017706, 0.017706, 0.031506},
     {{{0.083, -0.083, 0.026},
       {-0.083, 0.083, 0.026},
       {0.083, 0.083, 0.026},
       {-0.083, -0.083, 0.026}}},
     0.0},
    // model.sdf: base_link 2.0 kg, four rotor links of 0.016076923 kg at z 0.06.
    {"x500",
     2.0 + 4 * 0.016076923076923075,
     {0.0238909, 0.0238909, 0.0440000},
     {{{0.174, -0.174, 0.06}, {-0.174, 0.174, 0.06}, {0.174, 0.174, 0.06}, {-0.174, -0.174, 0.06}}},
     4 * 0.016076923076923075 * 0.06 / (2.0 + 4 * 0.016076923076923075)},
    // iris.sdf.jinja: base_link 1.5, /imu_link 0.015, gps0 0.01, four rotors of 0.005 at z 0.023.
    {"iris",
     1.545,
     {0.0305798, 0.0300338, 0.0575532},
     {{{0.13, -0.22, 0.023}, {-0.13, 0.2, 0.023}, {0.13, 0.22, 0.023}, {-0.13, -0.2, 0.023}}},
     4 * 0.005 * 0.023 / 1.545},
};

void PrintTo(const Source& s, std::ostream* os) { *os << s.name; }

class AirframeDataTest : public ::testing::TestWithParam<Source> {};

TEST_P(AirframeDataTest, MjcfAndSceneCompileAndAgreeWithAirframeToml) {
  const Source& src = GetParam();
  const toml::table toml = toml::parse_file(Folder(src.name) + "/airframe.toml");
  const std::string mjcf = toml["mjcf"].value_or(std::string());
  const std::string scene = toml["scene"].value_or(std::string());
  ASSERT_FALSE(mjcf.empty());
  ASSERT_FALSE(scene.empty());
  const ModelPtr drone = Compile(Folder(src.name) + "/" + mjcf);
  const ModelPtr with_floor = Compile(Folder(src.name) + "/" + scene);
  ASSERT_TRUE(drone && with_floor);
  for (const mjModel* m : {drone.get(), with_floor.get()}) {
    EXPECT_DOUBLE_EQ(m->opt.timestep, 0.002);
    EXPECT_EQ(m->nnumeric, 0) << "rotor constants live in airframe.toml, not in <custom>";
  }
  const mjModel* m = drone.get();

  const auto names = toml["names"];
  const std::string body_name = names["body"].value_or(std::string());
  const int body = mj_name2id(m, mjOBJ_BODY, body_name.c_str());
  ASSERT_GE(body, 0) << body_name;
  const int joint = mj_name2id(m, mjOBJ_JOINT, names["root_joint"].value_or(std::string()).c_str());
  ASSERT_GE(joint, 0);
  EXPECT_EQ(m->jnt_type[joint], mjJNT_FREE);
  EXPECT_EQ(m->jnt_bodyid[joint], body);
  EXPECT_EQ(m->nbody, 2) << "one rigid body beside the world";
  EXPECT_GE(mj_name2id(m, mjOBJ_SITE, names["imu_site"].value_or(std::string()).c_str()), 0);
  EXPECT_GE(mj_name2id(m, mjOBJ_CAMERA, names["camera"].value_or(std::string()).c_str()), 0);
  for (const char* sensor : {"position", "attitude", "linear_velocity", "body_rates"}) {
    EXPECT_GE(mj_name2id(m, mjOBJ_SENSOR, sensor), 0) << sensor;
  }

  // Mass and inertia: the sum of the source's links, about their common centre of mass, which is
  // the body origin (the env applies drag there).
  EXPECT_NEAR(m->body_mass[body], src.mass, 1e-6);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(m->body_inertia[3 * body + i], src.inertia[i], 1e-7) << i;
    EXPECT_NEAR(m->body_ipos[3 * body + i], 0.0, 1e-12) << i;
  }
  // MuJoCo keeps a diagonal inertia in the body frame: no rotation of the principal axes.
  EXPECT_NEAR(std::abs(m->body_iquat[4 * body]), 1.0, 1e-12);

  const double km = Number(toml["rotor"]["moment_constant"]);
  const toml::array* rotors = names["rotors"].as_array();
  const toml::array* spins = toml["rotor"]["spin"].as_array();
  ASSERT_TRUE(rotors && spins);
  ASSERT_EQ(rotors->size(), 4u);
  ASSERT_EQ(spins->size(), 4u);
  const int key = mj_name2id(m, mjOBJ_KEY, names["hover_key"].value_or(std::string()).c_str());
  ASSERT_GE(key, 0);
  double max_thrust = Number(toml["rotor"]["motor_constant"]) *
                      std::pow(Number(toml["rotor"]["max_rot_velocity"]), 2);
  for (int i = 0; i < 4; ++i) {
    const std::string rotor = rotors->at(i).value_or(std::string());
    const int site = mj_name2id(m, mjOBJ_SITE, rotor.c_str());
    const int act = mj_name2id(m, mjOBJ_ACTUATOR, rotor.c_str());
    ASSERT_GE(site, 0) << rotor;
    ASSERT_GE(act, 0) << rotor;
    EXPECT_EQ(m->actuator_trnid[2 * act], site);
    for (int k = 0; k < 3; ++k) {
      const double expected = src.rotor[i][k] - (k == 2 ? src.com_z : 0.0);
      EXPECT_NEAR(m->site_pos[3 * site + k], expected, 2e-5) << rotor << " axis " << k;
    }
    // Yaw reaction opposite to the spin: gear (0 0 1 0 0 -spin km).
    const double spin = spins->at(i).value_or(0.0);
    const mjtNum* gear = m->actuator_gear + 6 * act;
    EXPECT_EQ(gear[2], 1.0);
    EXPECT_NEAR(gear[5], -spin * km, 1e-12) << rotor;
    // The thrust range is what the rotor can give.
    EXPECT_NEAR(m->actuator_ctrlrange[2 * act + 1], max_thrust, 2e-4) << rotor;
    // Hover keyframe: each rotor carries m g / 4.
    EXPECT_NEAR(m->key_ctrl[key * m->nu + act], m->body_mass[body] * -m->opt.gravity[2] / 4, 1e-8);
  }
  // PX4 quad X with the spins on the diagonals: rotors 1 and 2 counter-clockwise.
  EXPECT_EQ(spins->at(0).value_or(0), 1);
  EXPECT_EQ(spins->at(1).value_or(0), 1);
  EXPECT_EQ(spins->at(2).value_or(0), -1);
  EXPECT_EQ(spins->at(3).value_or(0), -1);
}

// The hover keyframe holds in bare MuJoCo: thrust m g / 4 per rotor and no yaw torque left over.
TEST_P(AirframeDataTest, HoverKeyframeHoldsInBareMujoco) {
  const Source& src = GetParam();
  const toml::table toml = toml::parse_file(Folder(src.name) + "/airframe.toml");
  const ModelPtr m = Compile(Folder(src.name) + "/" + toml["scene"].value_or(std::string()));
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
