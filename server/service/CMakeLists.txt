# service: the gRPC services, validation, proto <-> domain conversion, the worker pool.
find_package(yaml-cpp REQUIRED)
find_package(CLI11 CONFIG QUIET)
graspd_library(graspd_service
  SOURCES logging.cpp worker_pool.cpp server_config.cpp auth.cpp plugin_conversion.cpp
          grasp_service.cpp server.cpp hand_models.cpp hand_conversion.cpp proto_geometry.cpp object_conversion.cpp
          object_store.cpp candidate_conversion.cpp planning.cpp evaluation.cpp
          evaluate_reactor.cpp
  PUBLIC_DEPS graspd_proto graspd_plugin graspd_hand graspd_geometry graspd_metrics graspd_sim gRPC::grpc++
              gRPC::grpc++_reflection
  PRIVATE_DEPS yaml-cpp)
