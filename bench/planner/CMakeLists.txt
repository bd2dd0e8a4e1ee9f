# Viewpoints + place paths + TSP per decision on an office-sized places graph, beside A* per pair.
add_executable(bench_navigation bench_navigation.cc)
target_link_libraries(bench_navigation PRIVATE dsgx::planner benchmark::benchmark)
dsgx_target_warnings(bench_navigation)
# Utility of the DSG: full evaluation vs incremental update per frame on the apartment map.
add_executable(bench_utility bench_utility.cc)
target_link_libraries(bench_utility PRIVATE dsgx::planner dsgx::render dsgx::mesh benchmark::benchmark)
dsgx_target_warnings(bench_utility)
# Whole decisions of the DSG planner while exploring the office: incremental vs a fresh planner.
add_executable(bench_decision bench_decision.cc)
target_link_libraries(bench_decision PRIVATE dsgx::planner dsgx::builder dsgx::mesh dsgx::render
                      dsgx::rooms benchmark::benchmark)
dsgx_target_warnings(bench_decision)
# Development tool: replay a trajectory and count places that keep their id but move (churn).
add_executable(place_churn place_churn.cc)
target_link_libraries(place_churn PRIVATE dsgx::builder dsgx::mesh nlohmann_json::nlohmann_json)
dsgx_target_warnings(place_churn)
