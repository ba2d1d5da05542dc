# graspctl, the command-line client: single RPCs, and campaigns run concurrently against one or
# many servers with results in SQLite. The library graspd_client is everything but main(), so
# tests and benchmarks can use the RPC layer, the campaign code and LocalServer directly.
find_package(yaml-cpp CONFIG REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(Threads REQUIRED)

graspd_library(graspd_client
  SOURCES
    campaign_plan.cpp
    campaign_runner.cpp
    campaign_spec.cpp
    channel.cpp
    cli.cpp
    cli_shorthand.cpp
    commands_campaign.cpp
    commands_rpc.cpp
    commands_servo.cpp
    console_progress.cpp
    endpoints.cpp
    grasp_client.cpp
    health_check.cpp
    local_server.cpp
    output_file.cpp
    proto_json.cpp
    request_parts.cpp
    result_export.cpp
    result_store.cpp
    server_session.cpp
    servo_scene.cpp
    sqlite.cpp
    summary.cpp
    yaml_reader.cpp
  PUBLIC_DEPS graspd_proto graspd_common nlohmann_json::nlohmann_json yaml-cpp Threads::Threads
  PRIVATE_DEPS SQLite::SQLite3 CLI11::CLI11 graspd_report graspd_vision)
# report, view and render (client/report/) use graspd_client's store and are called by its CLI.
add_subdirectory(report)

graspd_executable(graspctl SOURCES main.cpp DEPS graspd_client)

# `cmake --install ... --component runtime` (docker/Dockerfile): graspctl beside graspd, and the
# example campaigns where the container's jobs find them.
install(TARGETS graspctl RUNTIME DESTINATION bin COMPONENT runtime)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/examples/campaigns/ DESTINATION share/graspd/campaigns
        COMPONENT runtime FILES_MATCHING PATTERN "*.yaml")
