cmake_minimum_required(VERSION 3.25)
project(cellguard VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(CELLGUARD_WERROR "Treat warnings as errors" OFF)
option(CELLGUARD_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CELLGUARD_BENCH "Build the Google Benchmark executables" ON)

add_compile_options(-Wall -Wextra -Wpedantic)
# GCC 12 reports false -Wrestrict positives inside libstdc++'s std::string at -O2/-O3
# (GCC bug 105329); they point at char_traits.h, never at our code.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)
endif()
if(CELLGUARD_WERROR)
  add_compile_options(-Werror)
endif()
if(CELLGUARD_SANITIZE)
  # -g1: line tables only (after RelWithDebInfo's -g, so it wins). Sanitizer reports still
  # name file and line; the full debug info only made the CI build slower.
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined -g1)
  add_link_options(-fsanitize=address,undefined)
endif()
# x86-64-v2 (SSE4.2, SSSE3: every x86-64 CPU since 2009) in every build type: the robot's
# sweep kernels use SSE4.1 intrinsics, and the sanitizer build must compile the same code.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
  add_compile_options(-march=x86-64-v2)
endif()
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  add_compile_options(-O3)
endif()

# The shared data folder (robots, real depth frames) sits beside the repository.
get_filename_component(CELLGUARD_DEFAULT_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" ABSOLUTE)
set(CELLGUARD_SHARED_DIR "${CELLGUARD_DEFAULT_SHARED_DIR}" CACHE PATH "Folder holding data/robots and data/depth")

include(cmake/Dependencies.cmake)
include(cmake/Modules.cmake)

enable_testing()
include(GoogleTest)

# One static library per pipeline stage. The DEPS lists are the architecture
# (docs/architecture.md): a module may include only itself and what it lists.
cellguard_module(core      DEPS Eigen3::Eigen yaml-cpp fmt::fmt spdlog::spdlog)
cellguard_module(sensors   DEPS cellguard_core)
cellguard_module(robot     DEPS cellguard_core urdfdom::urdfdom_model assimp::assimp TBB::tbb)
cellguard_module(io        DEPS cellguard_core cellguard_sensors cellguard_robot cellguard_opencv nlohmann_json::nlohmann_json)
cellguard_module(sim       DEPS cellguard_core cellguard_sensors cellguard_robot cellguard_io embree TBB::tbb)
cellguard_module(fusion    DEPS cellguard_core cellguard_sensors TBB::tbb)
cellguard_module(background DEPS cellguard_core cellguard_fusion cellguard_robot)
cellguard_module(people    DEPS cellguard_core)
cellguard_module(safety    DEPS cellguard_core cellguard_people cellguard_robot)
cellguard_module(runtime   DEPS cellguard_core cellguard_sensors cellguard_robot cellguard_io cellguard_sim
                                cellguard_fusion cellguard_background cellguard_people cellguard_safety)
cellguard_module(placement DEPS cellguard_core cellguard_sensors cellguard_robot cellguard_sim cellguard_fusion
                                cellguard_background cellguard_io cellguard_safety)
cellguard_module(eval      DEPS cellguard_runtime cellguard_placement)
cellguard_module(app       DEPS cellguard_eval CLI11::CLI11)

cellguard_executable()
if(CELLGUARD_BENCH)
  cellguard_benchmarks()
endif()

# The background tests run the simulator and fusion on the default scenario.
if(TARGET test_background)
  target_link_libraries(test_background PRIVATE cellguard_sim)
endif()

# `cellguard bench fusion` runs OctoMap head to head (bench/fusion_harness.hpp).
if(TARGET cellguard_app)
  target_link_libraries(cellguard_app PRIVATE cellguard_octomap)
endif()
