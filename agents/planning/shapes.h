// Shape: one obstacle as plain geometry (type, centre, orientation, size) -> its signed distance
// to a point and its world bounding box. How a scene reaches the planner without MuJoCo.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>

#include "common/errors.h"

namespace airpilot::planning {

enum class ShapeType { kBox, kCylinder, kSphere, kCapsule };

// Sizes follow MuJoCo's geom convention, so the bridge copies them as they are:
//   box: half extents (x, y, z); cylinder and capsule: (radius, half length along local z, -);
//   sphere: (radius, -, -). Frames: world ENU, metres.
struct Shape {
  ShapeType type = ShapeType::kBox;
  std::string name;  // for messages ("start is inside obstacle 'obstacle_pillar_3'")
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // local -> world
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
};

Shape MakeBox(const std::string& name, const Eigen::Vector3d& center,
              const Eigen::Vector3d& half_extents,
              const Eigen::Matrix3d& rotation = Eigen::Matrix3d::Identity());
Shape MakeCylinder(const std::string& name, const Eigen::Vector3d& center, double radius,
                   double half_length,
                   const Eigen::Matrix3d& rotation = Eigen::Matrix3d::Identity());
Shape MakeSphere(const std::string& name, const Eigen::Vector3d& center, double radius);
Shape MakeCapsule(const std::string& name, const Eigen::Vector3d& center, double radius,
                  double half_length,
                  const Eigen::Matrix3d& rotation = Eigen::Matrix3d::Identity());

// Euclidean distance from p to the shape's surface, negative inside (exact for all four types).
double SignedDistance(const Shape& shape, const Eigen::Vector3d& p);

// The world axis-aligned box that holds the shape.
Eigen::AlignedBox3d WorldBounds(const Shape& shape);

// Throws BadInputError naming the shape if a size is not positive and finite or the
// rotation is not a rotation.
void CheckShape(const Shape& shape);

const char* ShapeTypeName(ShapeType type);

}  // namespace airpilot::planning
