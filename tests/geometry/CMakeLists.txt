graspd_test(geometry_test
  SOURCES
    bounding_volumes_test.cpp
    expression_surface_test.cpp
    mass_properties_test.cpp
    mesh_bvh_test.cpp
    mesh_loader_test.cpp
    mesh_simplify_test.cpp
    mesh_validation_test.cpp
    object_model_test.cpp
    parametric_surface_test.cpp
    primitives_test.cpp
    surface_library_test.cpp
  DEPS graspd_geometry graspd_cga)
graspd_test(geometry_ycb_test SOURCES ycb_mesh_test.cpp DEPS graspd_geometry LABELS dataset)
