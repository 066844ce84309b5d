# Version string with the git revision, refreshed at every build.
add_custom_target(chuteflow_version_header
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${PROJECT_BINARY_DIR}/generated/chuteflow_version.hpp
          -DVERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/version_run.cmake
  BYPRODUCTS ${PROJECT_BINARY_DIR}/generated/chuteflow_version.hpp)
