cmake_minimum_required(VERSION 3.25)
# PCL's CMake package needs the C language enabled.
project(pileplan VERSION 0.1.0 DESCRIPTION "Support relations and safe bimanual planning for piles"
        LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PILEPLAN_BUILD_TESTS "Build the GoogleTest suite" ON)
option(PILEPLAN_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(PILEPLAN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PILEPLAN_WERROR "Treat warnings as errors" OFF)
option(PILEPLAN_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; ASan+UBSan everywhere)" OFF)
# The Python package (python/): on by default where pybind11 is found. Not in sanitizer and
# fuzz builds, whose runtime a plain python3 does not load.
option(PILEPLAN_PYTHON "Build the Python bindings (pybind11)" ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
  set(CMAKE_C_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

include(cmake/PileplanWarnings.cmake)
if(PILEPLAN_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "PILEPLAN_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Coverage for libFuzzer and the sanitizers on every target; fuzz_* binaries add the engine.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Third-party libraries, all from Debian 12 packages.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fcl REQUIRED)  # its CMake package, not pkg-config (which adds -std=c++11)
find_package(CGAL REQUIRED)
find_package(Boost 1.74 REQUIRED COMPONENTS graph)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

include(GNUInstallDirs)

include(cmake/PileplanPython.cmake)
if(PILEPLAN_PYTHON_ENABLED)
  # The extension module is a shared object: the static libraries it links go in it.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

add_subdirectory(planner)
add_subdirectory(grounding)
add_subdirectory(src)

if(PILEPLAN_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(PILEPLAN_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(tests/benchmarks)
endif()

# After enable_testing(): its pytest suite registers CTests.
if(PILEPLAN_PYTHON_ENABLED)
  add_subdirectory(python)
endif()

# Installed package: find_package(pileplan) gives pileplan::planner and pileplan::grounding.
include(CMakePackageConfigHelpers)
install(DIRECTORY include/pileplan DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY domains/ DESTINATION ${CMAKE_INSTALL_DATADIR}/pileplan/domains)
install(EXPORT pileplanTargets NAMESPACE pileplan:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pileplan)
configure_package_config_file(cmake/pileplanConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/pileplanConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pileplan)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/pileplanConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/pileplanConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/pileplanConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pileplan)
