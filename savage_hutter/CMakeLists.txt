add_library(chuteflow_sh STATIC settings.cpp)
target_link_libraries(chuteflow_sh PUBLIC chuteflow_core SUNDIALS::arkode SUNDIALS::cvode
                                          SUNDIALS::nvecserial)
