cmake_minimum_required(VERSION 3.25)
project(goalkeeper VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(GK_WERROR "Treat compiler warnings as errors (CI turns this on)" OFF)
option(GK_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GK_BUILD_TESTS "Build the GoogleTest suites" ON)

if(GK_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # Under ASan Eigen stops assuming malloc is 16-byte aligned and pairs its allocations
  # differently from Debian's prebuilt PCL, which then frees them "badly". glibc's malloc
  # on x86-64 is 16-byte aligned, so the assumption holds.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(GkTarget)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(box2d REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)

if(GK_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

# Modules follow the report's Fig. 3 (vision -> planner -> arm), with the
# simulator at the edge. Each is one target gk::<module>; its public headers
# are include/gk/<module>/, its sources and tests src/<module>/.
add_subdirectory(src/common)
add_subdirectory(src/vision)
add_subdirectory(src/arm)
add_subdirectory(src/drivers)
add_subdirectory(src/planner)
add_subdirectory(src/config)
add_subdirectory(src/messages)
add_subdirectory(src/processes)
add_subdirectory(src/sim)
add_subdirectory(src/app)
