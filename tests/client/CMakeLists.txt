# client: graspctl's library. Unit tests need nothing running; the RPC tests use in-process
# fake servers; the end-to-end tests run the graspctl executable against fake_graspd, a
# stand-in for graspd that keeps its start-up contract (tests/client/fake_graspd_main.cpp).
graspd_library(graspd_client_fakes
  SOURCES fake_grasp_service.cpp
  PUBLIC_DEPS graspd_proto)
graspd_executable(fake_graspd SOURCES fake_graspd_main.cpp DEPS graspd_client_fakes)

graspd_test(client_unit_test
  SOURCES
    campaign_plan_test.cpp
    campaign_spec_test.cpp
    cli_shorthand_test.cpp
    endpoints_test.cpp
    result_export_test.cpp
    result_store_test.cpp
  DEPS graspd_client)

graspd_test(client_rpc_test
  SOURCES campaign_runner_test.cpp channel_tls_test.cpp local_server_test.cpp
  DEPS graspd_client graspd_client_fakes)
target_compile_definitions(client_rpc_test PRIVATE FAKE_GRASPD="$<TARGET_FILE:fake_graspd>")
add_dependencies(client_rpc_test fake_graspd)

graspd_test(client_graspctl_test
  SOURCES graspctl_test.cpp
  DEPS graspd_client)
target_compile_definitions(client_graspctl_test PRIVATE FAKE_GRASPD="$<TARGET_FILE:fake_graspd>"
                           GRASPCTL="$<TARGET_FILE:graspctl>")
add_dependencies(client_graspctl_test fake_graspd graspctl)
