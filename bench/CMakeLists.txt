# Benchmarks print figures (particle-steps per second, cell updates per second, peak memory);
# they are never timed assertions. Added by the solver issues.
add_executable(bench_compare compare_bench.cpp)
target_link_libraries(bench_compare PRIVATE chuteflow_app)
add_executable(bench_dem dem_bench.cpp)
target_link_libraries(bench_dem PRIVATE chuteflow_app)

# Savage-Hutter: cell updates per second on the default case (docs/performance.md).
add_executable(bench_sh bench_sh.cpp)
target_link_libraries(bench_sh PRIVATE chuteflow_app)

# DEM side by side with LAMMPS (bench/compare_lammps.sh) and linear cost / memory in N
# (docs/performance.md, DEM benchmarks).
add_executable(bench_dem_plane dem_plane_bench.cpp)
target_link_libraries(bench_dem_plane PRIVATE chuteflow_app)
add_executable(bench_dem_box dem_box_bench.cpp)
target_link_libraries(bench_dem_box PRIVATE chuteflow_app)

# Each benchmark once with tiny arguments, so that one that no longer runs fails the tests
# (label bench; it checks the exit code only, never a time).
add_test(NAME bench_smoke
         COMMAND ${CMAKE_COMMAND} -E env OMP_NUM_THREADS=1 sh -c
                 "set -e; d=$(mktemp -d); trap 'rm -rf $d' EXIT; \
                  $<TARGET_FILE:bench_sh> 0.02 noc; \
                  $<TARGET_FILE:bench_dem> 500 20 1; \
                  $<TARGET_FILE:bench_dem_box> 1 20 10 0 0 0 1 500; \
                  $<TARGET_FILE:bench_dem_plane> prepare $d 500 && $<TARGET_FILE:bench_dem_plane> run $d 20 1; \
                  $<TARGET_FILE:bench_compare> $d/compare --records 3")
set_tests_properties(bench_smoke PROPERTIES LABELS bench TIMEOUT 300)
