# Per-frame object update beside the voxel integration of the same frames (bundled scenes).
add_executable(bench_objects bench_objects.cc)
target_link_libraries(bench_objects PRIVATE dsgx::objects dsgx::places dsgx::render dsgx::mesh
                      benchmark::benchmark TBB::tbb)
dsgx_target_warnings(bench_objects)

# Explains the object metrics of the exhaustive tour: false positives and missed GT objects by cause.
add_executable(objects_diagnose objects_diagnose.cc)
target_link_libraries(objects_diagnose PRIVATE dsgx::objects dsgx::eval dsgx::places
                      dsgx::render dsgx::mesh TBB::tbb)
dsgx_target_warnings(objects_diagnose)
