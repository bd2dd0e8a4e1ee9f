# dsgx::spectral — spectral pose-graph uncertainty (thesis ch. 4): g2o/TORO I/O, Ceres
# optimisation, sparse/dense FIM criteria and their weighted-Laplacian estimates, replay; and the
# exploration-loop parts (thesis ch. 5): agent keyframe graph, hallucination, low-rank D-opt
# candidate evaluation, trajectory utility, stopping criterion.
# Independent of dsgx::core: links only Eigen, CHOLMOD and Ceres.
add_library(dsgx_spectral
  src/agent_graph.cc
  src/block_graph_matrix.cc
  src/criteria.cc
  src/fim.cc
  src/graph_io.cc
  src/hallucination.cc
  src/lanczos.cc
  src/laplacian.cc
  src/low_rank_dopt.cc
  src/optimizer.cc
  src/ordering_reuse.cc
  src/pose_graph.cc
  src/replay.cc
  src/sparse_cholesky.cc
  src/stopping_criterion.cc
  src/trajectory_utility.cc
)
add_library(dsgx::spectral ALIAS dsgx_spectral)
target_include_directories(dsgx_spectral PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(dsgx_spectral
  PUBLIC Eigen3::Eigen
  PRIVATE CHOLMOD::CHOLMOD Ceres::ceres)
dsgx_target_warnings(dsgx_spectral)

# dsgx::spectral_tools — replay outputs (CSV, JSON, PNG) on top of dsgx::core.
add_library(dsgx_spectral_tools
  src/replay_report.cc
)
add_library(dsgx::spectral_tools ALIAS dsgx_spectral_tools)
target_link_libraries(dsgx_spectral_tools
  PUBLIC dsgx::spectral dsgx::core nlohmann_json::nlohmann_json)
if(NOT TARGET OpenCV::imgcodecs)
  find_package(OpenCVModules REQUIRED)  # cmake/FindOpenCVModules.cmake
endif()
target_link_libraries(dsgx_spectral_tools PRIVATE OpenCV::core OpenCV::imgproc OpenCV::imgcodecs)
dsgx_target_warnings(dsgx_spectral_tools)
