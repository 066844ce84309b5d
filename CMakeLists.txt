cmake_minimum_required(VERSION 3.25)
project(chuteflow VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(CHUTEFLOW_NATIVE "Optimise for the build machine (-march=native) instead of x86-64-v3 (or v2)" OFF)
option(CHUTEFLOW_WERROR "Treat warnings as errors" ON)
option(CHUTEFLOW_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(CHUTEFLOW_TESTS "Build the GoogleTest suite" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

# Compiler options shared by every target of the project.
add_library(chuteflow_options INTERFACE)
target_compile_options(chuteflow_options INTERFACE -Wall -Wextra -Wpedantic)
# sqrt need not set errno (nothing reads it): no call after each one. No contraction of a * b + c
# into a fused multiply-add (x86-64-v3 has it): the results stay those of every other build, and
# mirror images and swapped contact partners stay exact.
target_compile_options(chuteflow_options INTERFACE -fno-math-errno -ffp-contract=off)
if(CHUTEFLOW_WERROR)
  target_compile_options(chuteflow_options INTERFACE -Werror)
endif()
if(CMAKE_BUILD_TYPE STREQUAL "Release" AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  if(CHUTEFLOW_NATIVE)
    target_compile_options(chuteflow_options INTERFACE -march=native)
  else()
    # x86-64-v3 (AVX2, FMA; CPUs since 2013-2015) when the build machine has it, else x86-64-v2:
    # the binary is built where it runs (scripts/build). Cached; -DCHUTEFLOW_X86_64_V3=OFF forces v2.
    include(CheckCXXSourceRuns)
    set(CMAKE_REQUIRED_FLAGS -march=x86-64-v2)
    check_cxx_source_runs(
      "int main() { __builtin_cpu_init(); return __builtin_cpu_supports(\"avx2\") && __builtin_cpu_supports(\"fma\") && __builtin_cpu_supports(\"bmi2\") && __builtin_cpu_supports(\"f16c\") ? 0 : 1; }"
      CHUTEFLOW_X86_64_V3)
    unset(CMAKE_REQUIRED_FLAGS)
    if(CHUTEFLOW_X86_64_V3)
      target_compile_options(chuteflow_options INTERFACE -march=x86-64-v3)
    else()
      target_compile_options(chuteflow_options INTERFACE -march=x86-64-v2)
    endif()
  endif()
endif()
if(CHUTEFLOW_SANITIZE)
  target_compile_options(chuteflow_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                     -fno-sanitize-recover=undefined)
  target_link_options(chuteflow_options INTERFACE -fsanitize=address,undefined)
endif()
target_include_directories(chuteflow_options INTERFACE ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(toml11 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenMP REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(NETCDF REQUIRED IMPORTED_TARGET netcdf)
include(cmake/sundials.cmake)
include(cmake/embed.cmake)
include(cmake/version.cmake)

if(CHUTEFLOW_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

add_subdirectory(core)
add_subdirectory(dem)
add_subdirectory(savage_hutter)
add_subdirectory(compare)
add_subdirectory(closure)
add_subdirectory(app)
add_subdirectory(bench)
if(CHUTEFLOW_TESTS)
  add_subdirectory(tests)
endif()
