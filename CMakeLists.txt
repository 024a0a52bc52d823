cmake_minimum_required(VERSION 3.22)
project(jamlab VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(JAMLAB_NATIVE "Tune for the build machine (-march=native)" ON)
option(JAMLAB_BUILD_TESTS "Build the GoogleTest suite" ON)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_compile_options(-Wall -Wextra -Wno-unused-parameter)
if(JAMLAB_NATIVE AND CMAKE_BUILD_TYPE STREQUAL "Release")
  add_compile_options(-march=native)
endif()
# Fused multiply-add where the compiler finds it: results stay bit-identical from run to run
# and across checkpoints of one binary; they may differ in the last bits between builds for
# different processors (-march), which is documented.
add_compile_options(-ffp-contract=fast)
# sqrt without errno lets the compiler inline it and share it between the normal and the
# tangential force of a contact; jamlab never reads errno.
add_compile_options(-fno-math-errno)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
find_package(Threads REQUIRED)
find_package(OpenMP REQUIRED)

# Version stamp: the git commit goes into every result file. It is taken at build time, by
# cmake/JamlabVersion.cmake, so a commit made after configuring is what the binaries report.
# A target whose sources include jamlab/version.hpp links jamlab_version: that gives it the
# header's folder and makes it wait for the stamp, so no target can read a stale one.
set(JAMLAB_VERSION_HEADER ${CMAKE_BINARY_DIR}/generated/jamlab/version.hpp)
set(JAMLAB_STAMP_COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
  -DOUTPUT=${JAMLAB_VERSION_HEADER} -DPROJECT_VERSION=${PROJECT_VERSION}
  -DCMAKE_CXX_COMPILER_ID=${CMAKE_CXX_COMPILER_ID}
  -DCMAKE_CXX_COMPILER_VERSION=${CMAKE_CXX_COMPILER_VERSION} -DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE}
  -P ${CMAKE_SOURCE_DIR}/cmake/JamlabVersion.cmake)
execute_process(COMMAND ${JAMLAB_STAMP_COMMAND})  # so the header exists from configure on
add_custom_target(jamlab_version_stamp COMMAND ${JAMLAB_STAMP_COMMAND}
  BYPRODUCTS ${JAMLAB_VERSION_HEADER} COMMENT "Stamping the git commit")
add_library(jamlab_version INTERFACE)
target_include_directories(jamlab_version INTERFACE ${CMAKE_BINARY_DIR}/generated)
add_dependencies(jamlab_version jamlab_version_stamp)

include(cmake/JamlabTesting.cmake)
include(cmake/JamlabLayers.cmake)

add_subdirectory(contract)
add_subdirectory(engine)
add_subdirectory(bench)
add_subdirectory(orchestrator)
if(JAMLAB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
