add_library(chuteflow_compare STATIC settings.cpp coarse_grain.cpp fields.cpp inputs.cpp output.cpp run.cpp)
target_link_libraries(chuteflow_compare PUBLIC chuteflow_core)
