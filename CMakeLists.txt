cmake_minimum_required(VERSION 3.25)
project(pbd_workbench VERSION 0.1.0 LANGUAGES C CXX)

# PBD Workbench: robot instruction by human demonstration (Kang, CMU thesis).
# One library per layer; dependencies point one way: core <- {io, render, vision} <- sessions <- app.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PBD_WERROR "Treat warnings as errors" OFF)
option(PBD_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PBD_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(PBD_BENCH "Build Google Benchmark programs" ON)
option(PBD_TESTS "Build tests" ON)

find_program(PBD_CCACHE ccache)
if(PBD_CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${PBD_CCACHE})
endif()

add_compile_options(-Wall -Wextra -Wpedantic)
if(PBD_WERROR)
  add_compile_options(-Werror)
endif()
if(PBD_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
if(PBD_FUZZ)
  # libFuzzer's coverage instrumentation (edge counters, comparison tracing) where the fuzz targets'
  # inputs are parsed and first checked: the io layer and the core files named in
  # core/CMakeLists.txt. Only the fuzz targets link the fuzzer main. Everywhere, it made the
  # sanitizer pass's numeric tests ~2× slower than ASan + UBSan alone (docs/building.md).
  set(PBD_FUZZ_COVERAGE -fsanitize=fuzzer-no-link)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(assimp REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(PkgConfig REQUIRED)

# Where the project's authored assets live (the resolver in io falls back to this).
set(PBD_ASSET_DIR "${PROJECT_SOURCE_DIR}/assets")
set(PBD_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data")

# Each layer: every .cc in its folder is part of its one library (tests and fuzzers live in tests/).
function(pbd_layer name)
  file(GLOB _src CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cc")
  add_library(${name} STATIC ${_src})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
endfunction()

add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(render)
add_subdirectory(vision)
add_subdirectory(sessions)
add_subdirectory(app)

if(PBD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PBD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()
