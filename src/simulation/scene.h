#pragma once
// Scene: the analytic surfaces of a simulated environment, grouped into objects, with the ray
// casting the scan simulator needs. Each surface is one ground-truth instance (a box is six planar
// instances of one object), with its class name, colour and reflectivity.
//
// Thread safety: castRay is const and may run on any number of threads once building is done.

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/vec.h"
#include "simulation/surfaces.h"

namespace pcan::simulation {

struct SceneSurface {
  std::uint32_t instanceId = 0;  // 1, 2, ... in the order added
  std::string className;         // semantic class: "wall", "floor", "table", "chair", ...
  std::string objectName;        // the piece it belongs to: "table 1", "chair 2"
  core::Rgb8 colour;
  float reflectivity = 0.5f;  // [0, 1], scales the return intensity
  SurfaceShape shape;
};

struct SceneHit {
  double distance;
  Eigen::Vector3d normal;  // unit, facing the ray's origin
  std::uint32_t surface;   // index into surfaces()
};

struct SurfaceLook {
  std::string objectName, className;
  core::Rgb8 colour;
  float reflectivity = 0.5f;
};

class Scene {
 public:
  // Returns the new surface's instance id.
  std::uint32_t add(const SurfaceLook& look, SurfaceShape shape);
  // A box as six planar faces (centre, half sizes along its own axes, turned by yaw about +z).
  void addBox(const SurfaceLook& look, const Eigen::Vector3d& centre, const Eigen::Vector3d& halfSize, double yaw = 0);

  // The nearest surface the ray meets within (0, maxRange].
  [[nodiscard]] std::optional<SceneHit> castRay(const Ray& ray, double maxRange) const;
  [[nodiscard]] const std::vector<SceneSurface>& surfaces() const { return m_surfaces; }

 private:
  // Surfaces of one object share a bounding box, tested first (a slab test per object, not per face).
  struct ObjectBounds {
    std::string name;
    Eigen::Vector3d min, max;
    std::vector<std::uint32_t> surfaces;
  };
  std::vector<SceneSurface> m_surfaces;
  std::vector<ObjectBounds> m_objects;
};

}  // namespace pcan::simulation
