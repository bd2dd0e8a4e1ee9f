# Google Benchmark binaries. Each prints dsgx's figure beside a baseline measured in the same run.
add_subdirectory(spectral)
add_subdirectory(render)
add_subdirectory(places)
add_subdirectory(objects)
add_subdirectory(builder)
add_subdirectory(planner)
add_subdirectory(baselines)
add_subdirectory(ssmi)
