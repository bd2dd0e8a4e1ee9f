# bench_spectral: Laplacian vs FIM criteria timings (needs ../shared; skips without it).
add_executable(bench_spectral bench_spectral.cc)
target_include_directories(bench_spectral PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(bench_spectral PRIVATE dsgx::spectral benchmark::benchmark)
dsgx_target_warnings(bench_spectral)

# bench_spectral_candidates: low-rank D-opt of hallucinated candidates vs refactorisation.
add_executable(bench_spectral_candidates bench_candidates.cc)
target_link_libraries(bench_spectral_candidates PRIVATE dsgx::spectral benchmark::benchmark)
dsgx_target_warnings(bench_spectral_candidates)
