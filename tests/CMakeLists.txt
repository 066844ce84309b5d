# chuteflow_add_test(NAME LABEL src...): one GoogleTest executable per module, each test
# registered with CTest under the module's label.
function(chuteflow_add_test name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE chuteflow_app GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE CHUTEFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             CHUTEFLOW_EXE="$<TARGET_FILE:chuteflow>")
  add_dependencies(${name} chuteflow)
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(core)
add_subdirectory(app)
add_subdirectory(compare)
add_subdirectory(dem)
add_subdirectory(savage_hutter)
add_subdirectory(validation)
