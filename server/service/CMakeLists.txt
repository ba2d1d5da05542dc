# service: the gRPC services, validation, proto <-> domain conversion, the worker pool, metrics.
find_package(yaml-cpp REQUIRED)
find_package(CLI11 CONFIG QUIET)
# Debian's libcivetweb-dev: the HTTP server of the Prometheus endpoint. Found by hand: its CMake
# package config also imports /usr/bin/civetweb, from a package graspd does not need.
find_path(GRASPD_CIVETWEB_INCLUDE civetweb.h REQUIRED)
find_library(GRASPD_CIVETWEB_LIBRARY civetweb REQUIRED)
add_library(graspd_civetweb INTERFACE)
target_include_directories(graspd_civetweb SYSTEM INTERFACE ${GRASPD_CIVETWEB_INCLUDE})
target_link_libraries(graspd_civetweb INTERFACE ${GRASPD_CIVETWEB_LIBRARY})
graspd_library(graspd_service
  SOURCES logging.cpp worker_pool.cpp server_config.cpp auth.cpp plugin_conversion.cpp
          grasp_service.cpp server.cpp hand_models.cpp hand_conversion.cpp proto_geometry.cpp object_conversion.cpp
          object_store.cpp candidate_conversion.cpp planning.cpp evaluation.cpp number_checks.cpp
          kinematic_evaluation.cpp
          evaluate_reactor.cpp metrics_text.cpp metrics_registry.cpp metrics_service.cpp
          metrics_http.cpp
          servo_session.cpp servo_stream.cpp servo_vision.cpp servo_service.cpp
  PUBLIC_DEPS graspd_proto graspd_plugin graspd_hand graspd_geometry graspd_metrics graspd_sim graspd_kinematic graspd_vision gRPC::grpc++
              gRPC::grpc++_reflection
  PRIVATE_DEPS yaml-cpp graspd_civetweb)
