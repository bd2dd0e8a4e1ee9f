# The browser viewer (viewer/src, three.js from npm) and what `dsgx serve` needs to serve it.
# When node and npm are on PATH the build runs scripts/build-viewer (npm ci from the lock file,
# then the esbuild bundle) into ${DSGX_VIEWER_DIR}; without them the bundle is not built and
# `dsgx serve` says so. dsgx::viewer carries cpp-httplib and the generated bundle path.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(HTTPLIB QUIET IMPORTED_TARGET cpp-httplib)
endif()
if(NOT HTTPLIB_FOUND)
  message(FATAL_ERROR "dsgx: dependency 'cpp-httplib' not found. Install the Debian package "
                      "'libcpp-httplib-dev' (or run scripts/install-deps).")
endif()

set(DSGX_VIEWER_DIR ${CMAKE_CURRENT_BINARY_DIR}/dist)
find_program(DSGX_NODE_PROGRAM node)
find_program(DSGX_NPM_PROGRAM npm)
if(DSGX_NODE_PROGRAM AND DSGX_NPM_PROGRAM)
  set(DSGX_VIEWER_BUILT ON PARENT_SCOPE)
  add_custom_command(
    OUTPUT ${DSGX_VIEWER_DIR}/viewer.js
    COMMAND ${PROJECT_SOURCE_DIR}/scripts/build-viewer ${DSGX_VIEWER_DIR}
    DEPENDS ${PROJECT_SOURCE_DIR}/scripts/build-viewer
            index.html
            package-lock.json
            package.json
            src/colors.js
            src/dsg_model.js
            src/lossless_json.js
            src/main.js
            src/mesh_load.js
            src/scene_view.js
            style.css
    COMMENT "Building the browser viewer (npm ci + esbuild) into ${DSGX_VIEWER_DIR}"
    VERBATIM)
  add_custom_target(dsgx_viewer_bundle ALL DEPENDS ${DSGX_VIEWER_DIR}/viewer.js)
else()
  set(DSGX_VIEWER_BUILT OFF PARENT_SCOPE)
  message(STATUS "dsgx: node/npm not found; the browser viewer is not built (scripts/install-deps "
                 "installs them)")
endif()

configure_file(viewer_dir.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/dsgx/viewer_dir.h @ONLY)
add_library(dsgx_viewer INTERFACE)
add_library(dsgx::viewer ALIAS dsgx_viewer)
target_include_directories(dsgx_viewer INTERFACE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(dsgx_viewer INTERFACE PkgConfig::HTTPLIB)
if(TARGET dsgx_viewer_bundle)
  # Followed transitively: whatever links dsgx::viewer builds after the bundle.
  add_dependencies(dsgx_viewer dsgx_viewer_bundle)
endif()
