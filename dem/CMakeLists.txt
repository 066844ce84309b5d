add_library(chuteflow_dem STATIC settings.cpp restitution.cpp system.cpp neighbours.cpp step.cpp energy.cpp
                                 state_io.cpp release.cpp output.cpp run.cpp spatial_sort.cpp
                                 lammps/input.cpp lammps/dump.cpp)
target_link_libraries(chuteflow_dem PUBLIC chuteflow_core)
