# service: the gRPC services, validation, proto <-> domain conversion, the worker pool.
find_package(yaml-cpp REQUIRED)
find_package(CLI11 CONFIG QUIET)
graspd_library(graspd_service
  SOURCES logging.cpp worker_pool.cpp server_config.cpp auth.cpp plugin_conversion.cpp
          grasp_service.cpp server.cpp
  PUBLIC_DEPS graspd_proto graspd_plugin gRPC::grpc++ gRPC::grpc++_reflection
  PRIVATE_DEPS yaml-cpp)
