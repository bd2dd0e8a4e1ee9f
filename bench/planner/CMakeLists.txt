# Viewpoints + place paths + TSP per decision on an office-sized places graph, beside A* per pair.
add_executable(bench_navigation bench_navigation.cc)
target_link_libraries(bench_navigation PRIVATE dsgx::planner benchmark::benchmark)
dsgx_target_warnings(bench_navigation)
