add_library(chuteflow_dem STATIC settings.cpp)
target_link_libraries(chuteflow_dem PUBLIC chuteflow_core)
