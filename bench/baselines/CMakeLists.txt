# Voxel-frontier extraction per update on the office: incremental vs full re-extraction.
add_executable(bench_frontier bench_frontier.cc)
target_link_libraries(bench_frontier PRIVATE dsgx::baselines dsgx::render dsgx::mesh benchmark::benchmark)
dsgx_target_warnings(bench_frontier)
