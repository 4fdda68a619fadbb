// Shapes and their rasterisation: exact signed distances, and an inflated grid whose free cells
// keep the inflation from every obstacle and face of the room, and whose blocked cells do not.
#include "agents/planning/occupancy_grid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "common/errors.h"

namespace airpilot::planning {
namespace {

Eigen::Matrix3d Rotation(double angle, const Eigen::Vector3d& axis) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

TEST(ShapesTest, SignedDistancesOfEachType) {
  const Shape box = MakeBox("b", {1, 2, 3}, {1, 0.5, 0.25});
  EXPECT_DOUBLE_EQ(SignedDistance(box, {3, 2, 3}), 1.0);
  EXPECT_DOUBLE_EQ(SignedDistance(box, {1, 2, 3}), -0.25);
  EXPECT_NEAR(SignedDistance(box, {3, 3.5, 3}), std::sqrt(2.0), 1e-12);  // off a corner edge
  // A box turned 90 degrees about z swaps its x and y extents.
  const Shape turned = MakeBox("t", {0, 0, 0}, {1, 0.5, 0.25}, Rotation(M_PI / 2, {0, 0, 1}));
  EXPECT_NEAR(SignedDistance(turned, {0, 1.5, 0}), 0.5, 1e-12);
  EXPECT_NEAR(SignedDistance(turned, {1.5, 0, 0}), 1.0, 1e-12);

  const Shape cylinder = MakeCylinder("c", {0, 0, 1}, 0.5, 1.0);
  EXPECT_DOUBLE_EQ(SignedDistance(cylinder, {2, 0, 1}), 1.5);
  EXPECT_DOUBLE_EQ(SignedDistance(cylinder, {0, 0, 3}), 1.0);
  EXPECT_DOUBLE_EQ(SignedDistance(cylinder, {0, 0, 1}), -0.5);
  const Shape lying = MakeCylinder("l", {0, 0, 0}, 0.5, 1.0, Rotation(M_PI / 2, {1, 0, 0}));
  EXPECT_NEAR(SignedDistance(lying, {0, 1.5, 0}), 0.5, 1e-12);  // its axis is now along y

  EXPECT_DOUBLE_EQ(SignedDistance(MakeSphere("s", {1, 1, 1}, 0.5), {1, 1, 3}), 1.5);
  const Shape capsule = MakeCapsule("p", {0, 0, 0}, 0.2, 1.0);
  EXPECT_NEAR(SignedDistance(capsule, {0, 0, 2}), 0.8, 1e-12);    // beyond the end cap
  EXPECT_NEAR(SignedDistance(capsule, {1, 0, 0.5}), 0.8, 1e-12);  // beside the side
}

TEST(ShapesTest, WorldBoundsHoldTheShape) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  const Eigen::Matrix3d r = Rotation(0.7, {1, 2, 3});
  for (const Shape& s :
       {MakeBox("b", {1, 1, 1}, {0.3, 0.2, 0.5}, r), MakeCylinder("c", {1, 1, 1}, 0.3, 0.6, r),
        MakeCapsule("p", {1, 1, 1}, 0.2, 0.5, r), MakeSphere("s", {1, 1, 1}, 0.4)}) {
    const Eigen::AlignedBox3d box = WorldBounds(s);
    for (int n = 0; n < 20000; ++n) {
      const Eigen::Vector3d p = Eigen::Vector3d(1, 1, 1) + Eigen::Vector3d(u(rng), u(rng), u(rng));
      if (SignedDistance(s, p) <= 0) {
        ASSERT_TRUE(box.contains(p)) << ShapeTypeName(s.type);
      }
    }
  }
}

TEST(ShapesTest, BadShapesAreRejectedByName) {
  try {
    CheckShape(MakeCylinder("obstacle_bad", {0, 0, 0}, -0.1, 1.0));
    FAIL();
  } catch (const airpilot::BadInputError& e) {
    EXPECT_NE(std::string(e.what()).find("obstacle_bad"), std::string::npos);
  }
  Eigen::Matrix3d mirror = Eigen::Matrix3d::Identity();
  mirror(0, 0) = -1;
  EXPECT_THROW(CheckShape(MakeBox("m", {0, 0, 0}, {1, 1, 1}, mirror)), airpilot::BadInputError);
}

TEST(OccupancyGridTest, DimsOfTheTargetRoom) {
  const GridDims d = DimsOf({{0, 0, 0}, {10, 10, 3}}, 0.05);
  EXPECT_EQ(d.nx, 200);
  EXPECT_EQ(d.ny, 200);
  EXPECT_EQ(d.nz, 60);
  EXPECT_THROW(DimsOf({{0, 0, 0}, {0, 10, 3}}, 0.05), airpilot::BadInputError);
  EXPECT_THROW(DimsOf({{0, 0, 0}, {1, 1, 1}}, 0.0), airpilot::BadInputError);
}

TEST(OccupancyGridTest, InflationKeepsTheDroneRadiusFromEveryObstacleAndFace) {
  const Room room{{0, 0, 0}, {4, 3, 2}};
  const std::vector<Shape> shapes = {
      MakeBox("box", {1, 1, 1}, {0.3, 0.2, 0.4}, Rotation(0.5, {0, 0, 1})),
      MakeCylinder("pillar", {3, 2, 1}, 0.15, 1.0), MakeSphere("ball", {2, 1.5, 1.5}, 0.25),
      MakeCapsule("beam", {2, 2.2, 0.6}, 0.1, 0.8, Rotation(M_PI / 2, {0, 1, 0}))};
  const double inflation = 0.3;
  const OccupancyGrid grid(room, shapes, 0.05, inflation);
  int64_t free = 0;
  const GridDims& d = grid.dims();
  for (int k = 0; k < d.nz; ++k) {
    for (int j = 0; j < d.ny; ++j) {
      for (int i = 0; i < d.nx; ++i) {
        const Eigen::Vector3d c = grid.CellCenter({i, j, k});
        double nearest = std::numeric_limits<double>::infinity();
        for (const Shape& s : shapes) nearest = std::min(nearest, SignedDistance(s, c));
        for (int a = 0; a < 3; ++a) {
          nearest = std::min({nearest, c[a] - room.min[a], room.max[a] - c[a]});
        }
        // Free exactly when the drone's sphere at the centre clears everything.
        ASSERT_EQ(grid.Blocked(i, j, k), nearest <= inflation) << c.transpose();
        free += !grid.Blocked(i, j, k);
      }
    }
  }
  EXPECT_EQ(free, grid.free_cells());
  EXPECT_GT(free, 0);
  // The padded border is blocked, so the search may step off the grid's edge into it.
  EXPECT_NE(grid.padded()[0], 0);
  EXPECT_NE(grid.padded()[grid.padded_size() - 1], 0);
}

}  // namespace
}  // namespace airpilot::planning
