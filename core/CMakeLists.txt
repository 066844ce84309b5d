chuteflow_embed_text(${CMAKE_CURRENT_BINARY_DIR}/default_case.cpp default_case_toml
                     ${PROJECT_SOURCE_DIR}/cases/chiou40_P1_h80.toml)
add_library(chuteflow_core STATIC
  case.cpp case_keys.cpp chute.cpp geometry_output.cpp keys.cpp netcdf.cpp netcdf_continue.cpp netcdf_records.cpp progress.cpp section_reader.cpp team.cpp
  toml_value.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/default_case.cpp)
add_dependencies(chuteflow_core chuteflow_version_header)
target_link_libraries(chuteflow_core PUBLIC chuteflow_options fmt::fmt toml11::toml11 PkgConfig::NETCDF
                                            Eigen3::Eigen OpenMP::OpenMP_CXX)
