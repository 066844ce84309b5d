add_library(chuteflow_app STATIC full_case.cpp cmd_check.cpp cmd_geometry.cpp cmd_dem.cpp cmd_sh.cpp cmd_compare.cpp
                                 cmd_report.cpp cmd_paired.cpp cmd_sweep.cpp
                                 stamp.cpp child.cpp run_lock.cpp paired.cpp report_tool.cpp sweep.cpp sweep_exec.cpp summary.cpp
                                 lammps_run.cpp sweep_slurm.cpp cmd_closure.cpp)
target_link_libraries(chuteflow_app PUBLIC chuteflow_core chuteflow_dem chuteflow_sh chuteflow_compare chuteflow_closure CLI11::CLI11)
target_compile_definitions(chuteflow_app PRIVATE CHUTEFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(chuteflow main.cpp)
set_target_properties(chuteflow PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(chuteflow PRIVATE chuteflow_app)
