# Spectral pose-graph tests. Tests reading ../shared skip when it is absent.
include(GoogleTest)

add_executable(test_spectral
  test_agent_graph.cc
  test_criteria.cc
  test_fim_datasets.cc
  test_graph_io.cc
  test_growing_graph.cc
  test_hallucination.cc
  test_lanczos.cc
  test_low_rank_dopt.cc
  test_stopping_criterion.cc
  test_trajectory_utility.cc
)
target_include_directories(test_spectral PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(test_spectral PRIVATE dsgx::spectral GTest::gtest_main)
dsgx_target_warnings(test_spectral)
gtest_discover_tests(test_spectral TEST_PREFIX "spectral." DISCOVERY_TIMEOUT 60)

add_executable(test_spectral_tools test_config_declare.cc test_replay.cc)
target_include_directories(test_spectral_tools PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(test_spectral_tools PRIVATE dsgx::spectral_tools GTest::gtest_main)
dsgx_target_warnings(test_spectral_tools)
gtest_discover_tests(test_spectral_tools TEST_PREFIX "spectral." DISCOVERY_TIMEOUT 60)
