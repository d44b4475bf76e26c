cmake_minimum_required(VERSION 3.20)
# C is enabled because find_package(HDF5) needs it.
project(isolayer VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
list(APPEND CMAKE_MODULE_PATH /usr/lib/x86_64-linux-gnu/cmake/OpenVDB)

option(ISOLAYER_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(ISOLAYER_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  # UBSan findings stop the program (a test fails) instead of printing and going on.
  add_compile_options(-fno-sanitize-recover=undefined)
endif()
# libFuzzer targets (tests/fuzz/, clang only): everything is built with coverage for the
# fuzzer and with ASan and UBSan, so one build directory serves the sanitizer test suite too.
option(ISOLAYER_FUZZ "Build the libFuzzer targets in tests/fuzz (clang; implies the sanitizers)" OFF)
if(ISOLAYER_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ISOLAYER_FUZZ needs clang: configure with -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CGAL REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(TBB REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(GTest REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
# CGAL warns loudly in Release about missing -frounding-math; it is needed for its exact kernels.
add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-frounding-math>)

include(cmake/Embed.cmake)
include(cmake/EmbedAtBuild.cmake)
add_subdirectory(common)
add_subdirectory(stages)

enable_testing()
add_subdirectory(tests)
add_subdirectory(bench)
if(ISOLAYER_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
