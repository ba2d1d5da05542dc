// graspd/server/service/object_conversion.cpp
#include "server/service/object_conversion.h"

#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>

#include <cmath>
#include <functional>
#include <map>
#include <set>
#include <stdexcept>

#include "server/common/sha256.h"
#include "server/common/strings.h"
#include "server/geometry/expression_surface.h"
#include "server/geometry/mesh_loader.h"
#include "server/geometry/mesh_object.h"
#include "server/geometry/parametric_object.h"
#include "server/geometry/primitive_object.h"
#include "server/geometry/surface_library.h"
#include "server/service/number_checks.h"
#include "server/service/proto_geometry.h"

namespace graspd::service {
namespace {

using SurfacePtr = std::shared_ptr<const geometry::ParametricSurface>;
using Parameters = std::map<std::string, double>;

struct NamedSurfaceMaker {
  Parameters defaults;  // every accepted parameter with its default
  std::function<SurfacePtr(const Parameters&)> make;
};

const std::map<std::string, NamedSurfaceMaker>& NamedSurfaces() {
  using namespace geometry;
  static const std::map<std::string, NamedSurfaceMaker> makers = {
      {"paper_table1_particle", {{}, [](const Parameters&) { return MakeTableOneParticle(); }}},
      {"paper_table1_cylinder",
       {{}, [](const Parameters&) { return MakeTableOneCylinder(TableOneMapping::kPaperTable1); }}},
      {"table1_cylinder_full",
       {{}, [](const Parameters&) { return MakeTableOneCylinder(TableOneMapping::kFullSurface); }}},
      {"paper_table1_plane", {{}, [](const Parameters&) { return MakeTableOnePlane(); }}},
      {"sphere",
       {{{"radius_m", 0.04}},
        [](const Parameters& p) { return MakeSphereSurface({p.at("radius_m")}); }}},
      {"ellipsoid",
       {{{"a_m", 0.05}, {"b_m", 0.04}, {"c_m", 0.03}},
        [](const Parameters& p) {
          return MakeEllipsoidSurface({Eigen::Vector3d(p.at("a_m"), p.at("b_m"), p.at("c_m"))});
        }}},
      {"box",
       {{{"x_m", 0.06}, {"y_m", 0.08}, {"z_m", 0.1}},
        [](const Parameters& p) {
          return MakeBoxSurface({Eigen::Vector3d(p.at("x_m"), p.at("y_m"), p.at("z_m"))});
        }}},
      {"torus",
       {{{"major_radius_m", 0.05}, {"minor_radius_m", 0.015}},
        [](const Parameters& p) {
          return MakeTorusSurface({p.at("major_radius_m"), p.at("minor_radius_m")});
        }}},
      {"superquadric",
       {{{"a_m", 0.04}, {"b_m", 0.04}, {"c_m", 0.04}, {"epsilon1", 0.5}, {"epsilon2", 0.5}},
        [](const Parameters& p) {
          return MakeSuperquadricSurface({Eigen::Vector3d(p.at("a_m"), p.at("b_m"), p.at("c_m")),
                                          p.at("epsilon1"), p.at("epsilon2")});
        }}},
      {"cylinder",
       {{{"radius_m", 0.03}, {"height_m", 0.1}},
        [](const Parameters& p) {
          return MakeCylinderSurface({p.at("radius_m"), p.at("height_m")});
        }}},
      {"cone",
       {{{"base_radius_m", 0.04}, {"height_m", 0.08}},
        [](const Parameters& p) {
          return MakeConeSurface({p.at("base_radius_m"), p.at("height_m")});
        }}},
      {"capsule",
       {{{"radius_m", 0.02}, {"length_m", 0.08}},
        [](const Parameters& p) {
          return MakeCapsuleSurface({p.at("radius_m"), p.at("length_m")});
        }}},
      {"cup", {{}, [](const Parameters&) { return MakeCupSurface(); }}},
      {"glass", {{}, [](const Parameters&) { return MakeGlassSurface(); }}},
      {"bottle", {{}, [](const Parameters&) { return MakeBottleSurface(); }}},
  };
  return makers;
}

// A primitive's size: positive, up to hi.
absl::Status CheckSize(double value, double lo, double hi, const std::string& field,
                       const char* unit) {
  return CheckInRange(value, lo, hi, /*lo_open=*/true, /*zero_is_default=*/false, field, unit);
}

absl::StatusOr<geometry::Primitive> PrimitiveFromProto(const v1::Primitive& p,
                                                       const std::string& field) {
  switch (p.shape_case()) {
    case v1::Primitive::kSphere: {
      if (auto s = CheckSize(p.sphere().radius_m(), 0, 1, field + ".sphere.radius_m", "m"); !s.ok())
        return s;
      return geometry::Sphere{p.sphere().radius_m()};
    }
    case v1::Primitive::kBox: {
      const auto& size = p.box().size_m();
      for (const auto& [name, v] :
           {std::pair{"x", size.x()}, std::pair{"y", size.y()}, std::pair{"z", size.z()}}) {
        if (auto s = CheckSize(v, 0, 2, Cat(field, ".box.size_m.", name), "m"); !s.ok()) return s;
      }
      return geometry::Box{Eigen::Vector3d(size.x(), size.y(), size.z())};
    }
    case v1::Primitive::kCylinder: {
      if (auto s = CheckSize(p.cylinder().radius_m(), 0, 1, field + ".cylinder.radius_m", "m");
          !s.ok())
        return s;
      if (auto s = CheckSize(p.cylinder().height_m(), 0, 2, field + ".cylinder.height_m", "m");
          !s.ok())
        return s;
      return geometry::Cylinder{p.cylinder().radius_m(), p.cylinder().height_m()};
    }
    case v1::Primitive::kCapsule: {
      if (auto s = CheckSize(p.capsule().radius_m(), 0, 1, field + ".capsule.radius_m", "m");
          !s.ok())
        return s;
      const double length = p.capsule().length_m();
      if (!std::isfinite(length) || length < 0 || length > 2) {
        return absl::InvalidArgumentError(
            Cat(field, ".capsule.length_m = ", length, ": must lie in [0, 2] m"));
      }
      return geometry::Capsule{p.capsule().radius_m(), length};
    }
    case v1::Primitive::SHAPE_NOT_SET:
      break;
  }
  return absl::InvalidArgumentError(
      Cat(field, ": no shape set (sphere, box, cylinder or capsule)"));
}

absl::StatusOr<SurfacePtr> NamedSurfaceFromProto(const v1::NamedSurface& named,
                                                 const std::string& field) {
  const auto& makers = NamedSurfaces();
  auto it = makers.find(named.name());
  if (it == makers.end()) {
    return absl::InvalidArgumentError(Cat(field, ".name = '", named.name().substr(0, 64),
                                          "': not a library surface (", DescribeNamedSurfaces(),
                                          ")"));
  }
  Parameters parameters = it->second.defaults;
  for (const auto& [name, value] : named.parameters()) {
    if (!parameters.count(name)) {
      return absl::InvalidArgumentError(Cat(field, ".parameters: surface '", named.name(),
                                            "' has no parameter '", name.substr(0, 64), "'"));
    }
    if (!std::isfinite(value)) {
      return absl::InvalidArgumentError(
          Cat(field, ".parameters[\"", name, "\"] = ", value, ": must be finite"));
    }
    parameters[name] = value;
  }
  return it->second.make(parameters);
}

// The format the request names, or the one its bytes show when it names none.
// @throws std::invalid_argument when the bytes show none (geometry::GuessMeshFormat).
absl::StatusOr<geometry::MeshFormat> FormatOf(const v1::MeshData& mesh, const std::string& field) {
  switch (mesh.format()) {
    case v1::MESH_FORMAT_UNSPECIFIED:
      return geometry::GuessMeshFormat(mesh.data(), field + ".data");
    case v1::MESH_FORMAT_STL:
      return geometry::MeshFormat::kStl;
    case v1::MESH_FORMAT_OBJ:
      return geometry::MeshFormat::kObj;
    case v1::MESH_FORMAT_PLY:
      return geometry::MeshFormat::kPly;
    default:
      return absl::InvalidArgumentError(Cat(field, ".format = ", static_cast<int>(mesh.format()),
                                            ": not a MeshFormat (0 guess, 1 STL, 2 OBJ, 3 PLY)"));
  }
}

// scale_to_m: 0 means 1 (metres); otherwise from micrometres to kilometres per file unit.
absl::StatusOr<double> MeshScale(const v1::MeshData& mesh, const std::string& field) {
  constexpr double kMinScale = 1e-6, kMaxScale = 1e3;
  if (mesh.scale_to_m() == 0.0) return 1.0;
  const double scale = mesh.scale_to_m();
  if (!std::isfinite(scale) || scale < kMinScale || scale > kMaxScale) {
    return absl::InvalidArgumentError(Cat(field, ".scale_to_m = ", scale, ": must lie in [",
                                          kMinScale, ", ", kMaxScale, "] (0: 1, metres)"));
  }
  return scale;
}

// Mesh bytes to a validated object. Beyond a size limit is ResourceExhausted, malformed data
// InvalidArgument (geometry::MeshTooLargeError tells them apart).
absl::StatusOr<std::shared_ptr<const geometry::MeshObject>> MeshFromProto(
    const v1::MeshData& mesh, const ObjectLimits& limits, const std::string& field,
    const std::string& name) {
  if (static_cast<std::int64_t>(mesh.data().size()) > limits.max_mesh_bytes) {
    return absl::ResourceExhaustedError(Cat(field, ".data: ", mesh.data().size(),
                                            " bytes exceed the limit of ", limits.max_mesh_bytes));
  }
  if (mesh.data().empty()) return absl::InvalidArgumentError(Cat(field, ".data: empty"));
  absl::StatusOr<double> scale = MeshScale(mesh, field);
  if (!scale.ok()) return scale.status();
  geometry::MeshLimits mesh_limits;
  mesh_limits.max_input_bytes = static_cast<std::size_t>(limits.max_mesh_bytes);
  mesh_limits.max_triangles = static_cast<std::size_t>(limits.max_mesh_triangles);
  const std::string source = name.empty() ? "mesh" : name;
  try {
    absl::StatusOr<geometry::MeshFormat> format = FormatOf(mesh, field);
    if (!format.ok()) return format.status();
    return geometry::LoadMeshObjectFromBytes(mesh.data(), *format, mesh_limits, source, *scale);
  } catch (const geometry::MeshTooLargeError& e) {
    return absl::ResourceExhaustedError(Cat(field, ": ", e.what()));
  } catch (const std::invalid_argument& e) {
    return absl::InvalidArgumentError(Cat(field, ": ", e.what()));
  }
}

}  // namespace

std::string DescribeNamedSurfaces() {
  std::string out;
  for (const auto& [name, maker] : NamedSurfaces()) {
    out += (out.empty() ? "" : "; ") + name;
    if (!maker.defaults.empty()) {
      out += "(";
      bool first = true;
      for (const auto& [p, v] : maker.defaults) {
        out += Cat(first ? "" : ", ", p, "=", v);
        first = false;
      }
      out += ")";
    }
  }
  return out;
}

absl::Status CheckObjectName(const v1::ObjectSpec& spec, const std::string& field) {
  constexpr std::size_t kMaxNameCharacters = 128;
  if (spec.name().size() <= kMaxNameCharacters) return absl::OkStatus();
  return absl::InvalidArgumentError(
      Cat(field, ".name: ", spec.name().size(), " characters, at most ", kMaxNameCharacters));
}

absl::StatusOr<BuiltObject> BuildObject(const v1::ObjectSpec& spec, const ObjectLimits& limits,
                                        const std::string& field) {
  if (absl::Status s = CheckObjectName(spec, field); !s.ok()) return s;
  BuiltObject out;
  try {
    switch (spec.shape_case()) {
      case v1::ObjectSpec::kPrimitive: {
        absl::StatusOr<geometry::Primitive> primitive =
            PrimitiveFromProto(spec.primitive(), field + ".primitive");
        if (!primitive.ok()) return primitive.status();
        out.model = geometry::PrimitiveObject::Create(*primitive);
        break;
      }
      case v1::ObjectSpec::kParametric: {
        const auto& parametric = spec.parametric();
        SurfacePtr surface;
        if (parametric.has_named()) {
          absl::StatusOr<SurfacePtr> named =
              NamedSurfaceFromProto(parametric.named(), field + ".parametric.named");
          if (!named.ok()) return named.status();
          surface = *named;
        } else if (parametric.has_expression()) {
          const auto& e = parametric.expression();
          geometry::ExpressionSurfaceSpec expression;
          expression.name = spec.name().empty() ? "expression" : spec.name();
          expression.hx = e.x();
          expression.hy = e.y();
          expression.hz = e.z();
          for (const auto& [k, v] : e.parameters())
            expression.parameters[k] = v;
          surface = geometry::ExpressionSurface::Create(expression);
        } else {
          return absl::InvalidArgumentError(
              Cat(field, ".parametric: set either named or expression"));
        }
        out.model = geometry::ParametricObject::Create(surface);
        break;
      }
      case v1::ObjectSpec::kMesh: {
        absl::StatusOr<std::shared_ptr<const geometry::MeshObject>> mesh =
            MeshFromProto(spec.mesh(), limits, field + ".mesh", spec.name());
        if (!mesh.ok()) return mesh.status();
        for (const std::string& repair : (*mesh)->repair_report().repairs) {
          out.repairs.push_back(repair);
        }
        out.model = *std::move(mesh);
        break;
      }
      case v1::ObjectSpec::kObjectId:
        return absl::InvalidArgumentError(Cat(field, ": an object_id must be resolved first"));
      case v1::ObjectSpec::SHAPE_NOT_SET:
        return absl::InvalidArgumentError(
            Cat(field, ": no shape set (primitive, parametric, mesh or object_id)"));
    }
    // Mass.
    if (spec.mass_case() == v1::ObjectSpec::kMassKg) {
      if (!(spec.mass_kg() > 0.0 && spec.mass_kg() <= 100.0)) {
        return absl::InvalidArgumentError(
            Cat(field, ".mass_kg = ", spec.mass_kg(), ": must lie in (0, 100] kg"));
      }
      out.mass_kg = spec.mass_kg();
    } else {
      const double density =
          spec.mass_case() == v1::ObjectSpec::kDensityKgM3 ? spec.density_kg_m3() : 1000.0;
      if (!(density > 0.0 && density <= 30000.0)) {
        return absl::InvalidArgumentError(
            Cat(field, ".density_kg_m3 = ", density, ": must lie in (0, 30000] kg/m^3"));
      }
      out.mass_kg = out.model->is_closed() ? out.model->MassFromDensity(density).mass_kg : 0.0;
    }
  } catch (const std::invalid_argument& e) {
    return absl::InvalidArgumentError(Cat(field, ": ", e.what()));
  }
  return out;
}

std::string ContentAddress(const v1::ObjectSpec& spec) {
  v1::ObjectSpec canonical = spec;
  canonical.clear_name();
  std::string bytes;
  // Deterministic serialisation: map fields sorted, so the same object gets the same id.
  {
    google::protobuf::io::StringOutputStream stream(&bytes);
    google::protobuf::io::CodedOutputStream coded(&stream);
    coded.SetSerializationDeterministic(true);
    canonical.SerializeToCodedStream(&coded);
  }
  return "sha256:" + Sha256Hex(bytes);
}

v1::ObjectSummary Summarise(const BuiltObject& object, const std::string& object_id) {
  const geometry::ObjectModel& m = *object.model;
  v1::ObjectSummary out;
  out.set_object_id(object_id);
  switch (m.kind()) {
    case geometry::ObjectKind::kPrimitive:
      out.set_kind("primitive");
      break;
    case geometry::ObjectKind::kParametric:
      out.set_kind("parametric");
      break;
    case geometry::ObjectKind::kMesh:
      out.set_kind("mesh");
      break;
  }
  out.set_triangle_count(static_cast<std::int64_t>(m.surface_mesh().triangles.size()));
  *out.mutable_bounding_box_min_m() = ToProto(m.bounding_box().min_O);
  *out.mutable_bounding_box_max_m() = ToProto(m.bounding_box().max_O);
  out.set_volume_m3(m.volume_m3());
  out.set_mass_kg(object.mass_kg);
  *out.mutable_centre_of_mass_m() = ToProto(m.reference_centre());
  *out.mutable_paper_centre_m() = ToProto(m.paper_centre());
  for (const std::string& r : object.repairs)
    out.add_repairs(r);
  return out;
}

}  // namespace graspd::service
