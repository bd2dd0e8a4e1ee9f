# ESDF + GVD incremental update per frame beside a batch recompute of the same map.
add_executable(bench_esdf bench_esdf.cc)
target_link_libraries(bench_esdf PRIVATE dsgx::places benchmark::benchmark)
dsgx_target_warnings(bench_esdf)
# Voxel-map integration per 640x480 frame beside OctoMap's insertPointCloud of the same points.
add_executable(bench_integration bench_integration.cc)
target_include_directories(bench_integration SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(bench_integration PRIVATE dsgx::places dsgx::mesh benchmark::benchmark TBB::tbb
                      ${OCTOMAP_LIBRARIES})
dsgx_target_warnings(bench_integration)
# The whole front end (integrate, ESDF / GVD, mesh) on bundled scenes beside OctoMap.
add_executable(bench_front_end bench_front_end.cc)
target_include_directories(bench_front_end SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(bench_front_end PRIVATE dsgx::places dsgx::render dsgx::mesh benchmark::benchmark
                      TBB::tbb ${OCTOMAP_LIBRARIES})
dsgx_target_warnings(bench_front_end)
# Place extraction per frame along a bundled scene's tour beside the GVD update of the same frames.
add_executable(bench_places bench_places.cc)
target_link_libraries(bench_places PRIVATE dsgx::places dsgx::render dsgx::mesh benchmark::benchmark)
dsgx_target_warnings(bench_places)
# Development tool: map a tour once (TSDF kept), re-extract places with other settings, score them.
add_executable(places_replay places_replay.cc)
target_link_libraries(places_replay PRIVATE dsgx::places dsgx::eval dsgx::render dsgx::mesh)
dsgx_target_warnings(places_replay)
# One objects/attach loop: 40 findNearestPlace scans beside a PlaceLocator build and 40 queries.
add_executable(bench_place_locator bench_place_locator.cc)
target_link_libraries(bench_place_locator PRIVATE dsgx::places benchmark::benchmark)
dsgx_target_warnings(bench_place_locator)
