add_library(chuteflow_closure STATIC fit.cpp measure.cpp run.cpp)
target_link_libraries(chuteflow_closure PUBLIC chuteflow_core chuteflow_sh chuteflow_compare)
