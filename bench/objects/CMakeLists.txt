# Per-frame object update beside the voxel integration of the same frames (bundled scenes).
add_executable(bench_objects bench_objects.cc)
target_link_libraries(bench_objects PRIVATE dsgx::objects dsgx::places dsgx::render dsgx::mesh
                      benchmark::benchmark TBB::tbb)
dsgx_target_warnings(bench_objects)
