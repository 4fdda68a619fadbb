#include "agents/planning/shapes.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "common/errors.h"

namespace airpilot::planning {
namespace {

Shape Make(ShapeType type, const std::string& name, const Eigen::Vector3d& center,
           const Eigen::Vector3d& size, const Eigen::Matrix3d& rotation) {
  Shape s;
  s.type = type;
  s.name = name;
  s.center = center;
  s.size = size;
  s.rotation = rotation;
  return s;
}

// Signed distance of a point to an axis-aligned extrusion: q holds (distance outside) per axis.
template <int N>
double BoxLike(const Eigen::Matrix<double, N, 1>& q) {
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

}  // namespace

Shape MakeBox(const std::string& name, const Eigen::Vector3d& center,
              const Eigen::Vector3d& half_extents, const Eigen::Matrix3d& rotation) {
  return Make(ShapeType::kBox, name, center, half_extents, rotation);
}

Shape MakeCylinder(const std::string& name, const Eigen::Vector3d& center, double radius,
                   double half_length, const Eigen::Matrix3d& rotation) {
  return Make(ShapeType::kCylinder, name, center, {radius, half_length, 0.0}, rotation);
}

Shape MakeSphere(const std::string& name, const Eigen::Vector3d& center, double radius) {
  return Make(ShapeType::kSphere, name, center, {radius, 0.0, 0.0}, Eigen::Matrix3d::Identity());
}

Shape MakeCapsule(const std::string& name, const Eigen::Vector3d& center, double radius,
                  double half_length, const Eigen::Matrix3d& rotation) {
  return Make(ShapeType::kCapsule, name, center, {radius, half_length, 0.0}, rotation);
}

double SignedDistance(const Shape& s, const Eigen::Vector3d& p) {
  const Eigen::Vector3d local = s.rotation.transpose() * (p - s.center);
  switch (s.type) {
    case ShapeType::kBox:
      return BoxLike<3>(local.cwiseAbs() - s.size);
    case ShapeType::kCylinder: {
      const Eigen::Vector2d q(local.head<2>().norm() - s.size[0], std::abs(local.z()) - s.size[1]);
      return BoxLike<2>(q);
    }
    case ShapeType::kSphere:
      return local.norm() - s.size[0];
    case ShapeType::kCapsule: {
      const double z = std::clamp(local.z(), -s.size[1], s.size[1]);
      return (local - Eigen::Vector3d(0.0, 0.0, z)).norm() - s.size[0];
    }
  }
  return 0.0;
}

Eigen::AlignedBox3d WorldBounds(const Shape& s) {
  // Half extents of the local box that holds the shape.
  const double r = s.size[0];
  const Eigen::Vector3d half = s.type == ShapeType::kBox      ? s.size
                               : s.type == ShapeType::kSphere ? Eigen::Vector3d(r, r, r)
                               : s.type == ShapeType::kCapsule
                                   ? Eigen::Vector3d(r, r, s.size[1] + r)
                                   : Eigen::Vector3d(r, r, s.size[1]);
  // A rotated box's world half extents are |R| times the local ones.
  const Eigen::Vector3d world_half = s.rotation.cwiseAbs() * half;
  return Eigen::AlignedBox3d(s.center - world_half, s.center + world_half);
}

void CheckShape(const Shape& s) {
  const int used = s.type == ShapeType::kBox ? 3 : s.type == ShapeType::kSphere ? 1 : 2;
  for (int i = 0; i < used; ++i) {
    if (!std::isfinite(s.size[i]) || s.size[i] <= 0.0) {
      throw BadInputError("obstacle '" + s.name + "' (" + ShapeTypeName(s.type) +
                          "): every size must be positive and finite");
    }
  }
  if (!s.center.allFinite() || !s.rotation.allFinite() ||
      !(s.rotation.transpose() * s.rotation).isIdentity(1e-6) || s.rotation.determinant() < 0) {
    throw BadInputError("obstacle '" + s.name +
                        "': centre must be finite and orientation a rotation");
  }
}

const char* ShapeTypeName(ShapeType type) {
  switch (type) {
    case ShapeType::kBox:
      return "box";
    case ShapeType::kCylinder:
      return "cylinder";
    case ShapeType::kSphere:
      return "sphere";
    case ShapeType::kCapsule:
      return "capsule";
  }
  return "?";
}

}  // namespace airpilot::planning
