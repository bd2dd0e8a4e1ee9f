# dsgx::core — configuration, logging, timers, progress, atomic file output.
add_library(dsgx_core
  src/color.cc
  src/config.cc
  src/io.cc
  src/log.cc
  src/progress.cc
  src/timing.cc
)
add_library(dsgx::core ALIAS dsgx_core)
target_include_directories(dsgx_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/generated>)
target_link_libraries(dsgx_core
  PUBLIC nlohmann_json::nlohmann_json spdlog::spdlog fmt::fmt
  PRIVATE yaml-cpp)
dsgx_target_warnings(dsgx_core)
