cmake_minimum_required(VERSION 3.25)
project(dsgx VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)

option(DSGX_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(DSGX_BUILD_TESTS "Build the GoogleTest suites" ON)
option(DSGX_BUILD_BENCH "Build the Google Benchmark binaries" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

include(DsgxWarnings)
include(DsgxDependencies)

if(DSGX_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

set(DSGX_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
configure_file(cmake/version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/dsgx/version.h @ONLY)

# Modules, in dependency order (each depends only on those above it).
add_subdirectory(core)
add_subdirectory(dsg)
add_subdirectory(planner/spectral)
add_subdirectory(mesh)
add_subdirectory(render)
add_subdirectory(places)
add_subdirectory(objects)
add_subdirectory(rooms)
add_subdirectory(eval)
add_subdirectory(builder)
add_subdirectory(planner)
add_subdirectory(app)

if(DSGX_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(DSGX_BUILD_BENCH AND NOT DSGX_SANITIZE)
  add_subdirectory(bench)
endif()
