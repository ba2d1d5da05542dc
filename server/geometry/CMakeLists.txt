# geometry: object models (parametric surfaces, meshes, primitives), their queries and mass
# properties. assimp (mesh files) and muparser (user expressions) stay private: no public
# header includes them.
find_package(assimp CONFIG REQUIRED)
find_package(muparser CONFIG REQUIRED)

graspd_library(graspd_geometry
  SOURCES
    bounding_volumes.cpp
    expression_surface.cpp
    mass_properties.cpp
    mesh.cpp
    mesh_bvh.cpp
    mesh_export.cpp
    mesh_loader.cpp
    mesh_object.cpp
    mesh_simplify.cpp
    mesh_validation.cpp
    detail/half_edges.cpp
    object_model.cpp
    parametric_object.cpp
    parametric_surface.cpp
    primitive_object.cpp
    primitives.cpp
    revolution_surface.cpp
    surface_library.cpp
    triangle_geometry.cpp
  PUBLIC_DEPS Eigen3::Eigen graspd_common
  PRIVATE_DEPS assimp::assimp muparser::muparser)
