cmake_minimum_required(VERSION 3.25)
project(sphlab VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SPHLAB_NATIVE "Optimise for the building machine (-march=native)" ON)
set(SPHLAB_SANITIZE "" CACHE STRING "Sanitizers to build with: address,undefined or thread")
# The lanes of sim/core/simd.hpp: AVX-512 where the compiler targets it, else portable loops.
option(SPHLAB_SIMD_PORTABLE "Use the portable lanes everywhere, even where AVX-512 is available" OFF)
option(SPHLAB_PORTABLE_TESTS "Also build the gravity and neighbour code with the portable lanes and test it (test_sim_portable)" ON)

add_compile_options(-Wall -Wextra)
# No code reads errno after a math call; without this, sqrt cannot be vectorised.
add_compile_options(-fno-math-errno)
if(SPHLAB_NATIVE)
  add_compile_options(-march=native)
endif()
if(SPHLAB_SIMD_PORTABLE)
  add_compile_definitions(SPHLAB_SIMD_PORTABLE)
endif()
# libFuzzer targets under fuzz/ (fuzz/README.md); every build has their replay tests.
option(SPHLAB_FUZZ "Build the libFuzzer targets (needs clang: CMAKE_CXX_COMPILER=clang++)" OFF)
if(SPHLAB_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SPHLAB_FUZZ=ON needs clang's libFuzzer, and the C++ compiler is "
      "${CMAKE_CXX_COMPILER_ID} (${CMAKE_CXX_COMPILER}): configure a fresh build folder with "
      "-DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DSPHLAB_FUZZ=ON")
  endif()
  if(SPHLAB_SANITIZE)
    message(FATAL_ERROR "SPHLAB_FUZZ=ON builds with address,undefined itself; leave SPHLAB_SANITIZE empty")
  endif()
  # Everything is instrumented for coverage and checked by ASan and UBSan; only the fuzz
  # targets link libFuzzer's main (fuzz/CMakeLists.txt).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()
if(SPHLAB_SANITIZE)
  # -fno-sanitize-recover: undefined behaviour fails the test that meets it (by default
  # UBSan prints and goes on, and a passing test hides the report).
  add_compile_options(-fsanitize=${SPHLAB_SANITIZE} -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=${SPHLAB_SANITIZE})
endif()

# Every dependency comes from Debian's packages (see setup.sh) and is found here.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
find_package(PNG REQUIRED)
find_package(GSL REQUIRED)
find_package(Freetype REQUIRED)
find_package(fmt REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(GTest REQUIRED)
find_package(Threads REQUIRED)
# Debian's serial HDF5 (libhdf5-dev), for the snapshots (sim/io).
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET libavcodec libavformat libavutil libswscale)

add_subdirectory(common)
add_subdirectory(sim)
add_subdirectory(render)
add_subdirectory(validate)
add_subdirectory(sim/analysis)
add_subdirectory(sim/io)
add_subdirectory(sim/app)

enable_testing()
add_subdirectory(tests)
add_subdirectory(fuzz)
