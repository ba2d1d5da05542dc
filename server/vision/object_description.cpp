// graspd/server/vision/object_description.cpp: object.yaml and the model built from it.
#include "server/vision/object_description.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "server/common/strings.h"
#include "server/geometry/mesh_loader.h"
#include "server/geometry/mesh_object.h"
#include "server/geometry/mesh_validation.h"
#include "server/geometry/primitive_object.h"
#include "server/vision/detail/yaml_fields.h"

namespace graspd::vision {
namespace {

constexpr std::string_view kSource = "object.yaml";

absl::Status CheckPositive(double value, std::string_view field) {
  if (!std::isfinite(value) || !(value > 0.0)) {
    return absl::InvalidArgumentError(
        Cat("object ", field, " = ", value, ": must be a positive finite number"));
  }
  return absl::OkStatus();
}

}  // namespace

std::string_view ObjectTypeName(ObjectType type) {
  switch (type) {
    case ObjectType::kCylinder:
      return "cylinder";
    case ObjectType::kDisk:
      return "disk";
    case ObjectType::kBox:
      return "box";
    case ObjectType::kSphere:
      return "sphere";
    case ObjectType::kMesh:
      return "mesh";
  }
  return "unknown";
}

absl::Status ValidateObjectDescription(const ObjectDescription& d) {
  switch (d.type) {
    case ObjectType::kCylinder:
    case ObjectType::kDisk:
      if (absl::Status s = CheckPositive(d.radius_m, "radius_m"); !s.ok()) return s;
      if (absl::Status s = CheckPositive(d.height_m, "height_m"); !s.ok()) return s;
      break;
    case ObjectType::kSphere:
      if (absl::Status s = CheckPositive(d.radius_m, "radius_m"); !s.ok()) return s;
      break;
    case ObjectType::kBox:
      for (int i = 0; i < 3; ++i) {
        if (absl::Status s = CheckPositive(d.size_m[i], Cat("size_m(", i, ")")); !s.ok()) return s;
      }
      break;
    case ObjectType::kMesh:
      if (d.file.empty()) return absl::InvalidArgumentError("object file: must name a mesh file");
      if (absl::Status s = CheckPositive(d.scale, "scale"); !s.ok()) return s;
      break;
  }
  if (d.colour_bgr) {
    for (int i = 0; i < 3; ++i) {
      const double c = (*d.colour_bgr)[i];
      if (!std::isfinite(c) || c < 0.0 || c > 255.0) {
        return absl::InvalidArgumentError(
            Cat("object colour_bgr(", i, ") = ", c, ": must be in [0, 255]"));
      }
    }
  }
  return absl::OkStatus();
}

absl::StatusOr<ObjectDescription> ParseObjectYaml(std::string_view yaml_text) {
  absl::StatusOr<cv::FileStorage> fs = detail::OpenYamlText(yaml_text, kSource);
  if (!fs.ok()) return fs.status();
  absl::StatusOr<std::string> type = detail::ReadString(*fs, "type", kSource);
  if (!type.ok()) return type.status();
  ObjectDescription d;
  const auto real = [&](const char* key, double& out) -> absl::Status {
    absl::StatusOr<double> value = detail::ReadReal(*fs, key, kSource);
    if (!value.ok()) return value.status();
    out = *value;
    return absl::OkStatus();
  };
  if (*type == "cylinder" || *type == "disk") {
    d.type = *type == "disk" ? ObjectType::kDisk : ObjectType::kCylinder;
    if (absl::Status s = real("radius_m", d.radius_m); !s.ok()) return s;
    if (absl::Status s = real("height_m", d.height_m); !s.ok()) return s;
  } else if (*type == "sphere") {
    d.type = ObjectType::kSphere;
    if (absl::Status s = real("radius_m", d.radius_m); !s.ok()) return s;
  } else if (*type == "box") {
    d.type = ObjectType::kBox;
    absl::StatusOr<Eigen::MatrixXd> size = detail::ReadMatrix(*fs, "size_m", 3, 1, kSource);
    if (!size.ok()) return size.status();
    d.size_m = *size;
  } else if (*type == "mesh") {
    d.type = ObjectType::kMesh;
    absl::StatusOr<std::string> file = detail::ReadString(*fs, "file", kSource);
    if (!file.ok()) return file.status();
    d.file = *file;
    if (detail::HasKey(*fs, "scale")) {
      if (absl::Status s = real("scale", d.scale); !s.ok()) return s;
    }
  } else {
    return absl::InvalidArgumentError(
        Cat(kSource, " type = \"", *type, "\": must be cylinder, disk, box, sphere or mesh"));
  }
  if (detail::HasKey(*fs, "colour_bgr")) {
    absl::StatusOr<Eigen::MatrixXd> colour = detail::ReadMatrix(*fs, "colour_bgr", 3, 1, kSource);
    if (!colour.ok()) return colour.status();
    d.colour_bgr = Eigen::Vector3d(*colour);
  }
  if (absl::Status s = ValidateObjectDescription(d); !s.ok()) return s;
  return d;
}

absl::StatusOr<std::string> FormatObjectYaml(const ObjectDescription& d) {
  if (absl::Status s = ValidateObjectDescription(d); !s.ok()) return s;
  cv::FileStorage fs(
      ".yaml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML);
  fs << "type" << std::string(ObjectTypeName(d.type));
  switch (d.type) {
    case ObjectType::kCylinder:
    case ObjectType::kDisk:
      fs << "radius_m" << d.radius_m << "height_m" << d.height_m;
      break;
    case ObjectType::kSphere:
      fs << "radius_m" << d.radius_m;
      break;
    case ObjectType::kBox:
      fs << "size_m" << detail::ToCvMat(d.size_m);
      break;
    case ObjectType::kMesh:
      fs << "file" << d.file << "scale" << d.scale;
      break;
  }
  if (d.colour_bgr) fs << "colour_bgr" << detail::ToCvMat(*d.colour_bgr);
  return fs.releaseAndGetString();
}

absl::StatusOr<std::shared_ptr<const geometry::ObjectModel>> BuildObjectModel(
    const ObjectDescription& d, const std::filesystem::path& base_dir) {
  if (absl::Status s = ValidateObjectDescription(d); !s.ok()) return s;
  try {
    switch (d.type) {
      case ObjectType::kCylinder:
      case ObjectType::kDisk:
        return std::shared_ptr<const geometry::ObjectModel>(geometry::PrimitiveObject::Create(
            geometry::Cylinder{.radius_m = d.radius_m, .length_m = d.height_m}));
      case ObjectType::kSphere:
        return std::shared_ptr<const geometry::ObjectModel>(
            geometry::PrimitiveObject::Create(geometry::Sphere{.radius_m = d.radius_m}));
      case ObjectType::kBox:
        return std::shared_ptr<const geometry::ObjectModel>(
            geometry::PrimitiveObject::Create(geometry::Box{.size_m = d.size_m}));
      case ObjectType::kMesh: {
        const std::filesystem::path path = base_dir / d.file;
        std::ifstream in(path, std::ios::binary);
        if (!in) return absl::NotFoundError(Cat("object file ", path.string(), ": cannot open"));
        std::stringstream bytes;
        bytes << in.rdbuf();
        const geometry::MeshLimits limits;
        geometry::TriangleMesh raw = geometry::ParseMeshBytes(
            bytes.str(), geometry::ParseMeshFormat(path.extension().string()), limits,
            path.string());
        for (Eigen::Vector3d& v : raw.vertices)
          v *= d.scale;
        return std::shared_ptr<const geometry::ObjectModel>(geometry::MeshObject::Create(
            geometry::ValidateAndRepairMesh(raw, limits, path.string()), path.stem().string()));
      }
    }
  } catch (const std::invalid_argument& e) {
    return absl::InvalidArgumentError(Cat("object: ", e.what()));
  }
  return absl::InvalidArgumentError("object type: unknown");
}

ObjectSymmetry SymmetryOf(ObjectType type) {
  switch (type) {
    case ObjectType::kCylinder:
    case ObjectType::kDisk:
      return ObjectSymmetry::kAxialZ;
    case ObjectType::kSphere:
      return ObjectSymmetry::kSpherical;
    case ObjectType::kBox:
    case ObjectType::kMesh:
      return ObjectSymmetry::kNone;
  }
  return ObjectSymmetry::kNone;
}

ObjectSymmetry SymmetryOf(const geometry::ObjectModel& model) {
  const auto* primitive = dynamic_cast<const geometry::PrimitiveObject*>(&model);
  if (primitive == nullptr) return ObjectSymmetry::kNone;
  if (std::holds_alternative<geometry::Sphere>(primitive->primitive())) {
    return ObjectSymmetry::kSpherical;
  }
  if (std::holds_alternative<geometry::Cylinder>(primitive->primitive()) ||
      std::holds_alternative<geometry::Capsule>(primitive->primitive())) {
    return ObjectSymmetry::kAxialZ;
  }
  return ObjectSymmetry::kNone;
}

}  // namespace graspd::vision
