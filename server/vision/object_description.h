// graspd/server/vision/object_description.h: the object a stereo stream shows (object.yaml of
// formats/stereo-stream.md), the ObjectModel built from it, and its visual symmetry.
//
// object.yaml keys: type (cylinder | disk | box | sphere | mesh); radius_m, height_m
// (cylinder, disk: axis +z of O, centred on O's origin; a disk is a short cylinder); size_m
// (box, 3x1 full edge lengths along x, y, z of O); radius_m (sphere); file, scale (mesh: a
// path relative to the stream folder and the factor from its units to metres); optional
// colour_bgr (3x1, 0..255: the nominal colour, for segmentation).
//
// Symmetry says which part of the pose a silhouette cannot show:
//   kAxialZ     rotation about O's z axis (cylinder, disk): estimators report the axis
//               direction and hold the angle about it at the prior's value; errors are
//               measured on the axis direction (pose_error.h).
//   kSpherical  all rotation (sphere): only the position is observable.
//   kNone       the full pose (boxes and meshes; a box's discrete 180-degree symmetries are
//               not modelled: tracking keeps the branch of its prior).
// Units: metres; colours 0..255 in B, G, R order.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "server/geometry/object_model.h"

namespace graspd::vision {

enum class ObjectType { kCylinder, kDisk, kBox, kSphere, kMesh };
std::string_view ObjectTypeName(ObjectType type);  // "cylinder", "disk", ...

enum class ObjectSymmetry { kNone, kAxialZ, kSpherical };

struct ObjectDescription {
  ObjectType type = ObjectType::kCylinder;
  double radius_m = 0.04;                                    // cylinder, disk, sphere
  double height_m = 0.1;                                     // cylinder, disk
  Eigen::Vector3d size_m = Eigen::Vector3d::Constant(0.05);  // box
  std::string file;                                          // mesh, relative to the stream folder
  double scale = 1.0;                                        // mesh units to metres
  std::optional<Eigen::Vector3d> colour_bgr;                 // 0..255
};

// Sizes positive and finite, file non-empty for meshes, scale positive, colour in [0, 255].
absl::Status ValidateObjectDescription(const ObjectDescription& description);

absl::StatusOr<ObjectDescription> ParseObjectYaml(std::string_view yaml_text);
absl::StatusOr<std::string> FormatObjectYaml(const ObjectDescription& description);

// The model: a PrimitiveObject (cylinder for disks too, sphere, box) or a MeshObject loaded
// from base_dir / file and scaled. InvalidArgument with the loader's message if it fails.
absl::StatusOr<std::shared_ptr<const geometry::ObjectModel>> BuildObjectModel(
    const ObjectDescription& description, const std::filesystem::path& base_dir = {});

ObjectSymmetry SymmetryOf(ObjectType type);
// From a model: primitive cylinders and capsules kAxialZ, spheres kSpherical, else kNone.
ObjectSymmetry SymmetryOf(const geometry::ObjectModel& model);

}  // namespace graspd::vision
