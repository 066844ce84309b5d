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
