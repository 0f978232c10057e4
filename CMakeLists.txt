cmake_minimum_required(VERSION 3.22)
project(usv_hunt VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

# Warnings for our own targets only; generated DDS code gets its own, laxer set.
set(USV_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast
    -Wcast-align -Woverloaded-virtual -Wconversion -Wno-sign-conversion)

# Every external dependency is found here, and only here.
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fcl 0.7 REQUIRED)
find_package(yaml-cpp 0.7 REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_package(GTest REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
pkg_check_modules(LIBGPS REQUIRED IMPORTED_TARGET libgps)  # usv_gpsd_bridge (Debian libgps-dev)
find_program(FASTDDSGEN fastddsgen REQUIRED)
find_package(Python3 REQUIRED COMPONENTS Interpreter)  # idl/generate_fields.py
# Optional: another vendor's bridge and reader for the system tests (tests/tools/cyclone).
find_package(CycloneDDS QUIET)

function(usv_library name alias)
  add_library(${name} ${ARGN})
  add_library(${alias} ALIAS ${name})
  target_compile_options(${name} PRIVATE ${USV_WARNINGS})
endfunction()

function(usv_executable name)
  add_executable(${name} ${ARGN})
  target_compile_options(${name} PRIVATE ${USV_WARNINGS})
endfunction()

enable_testing()

add_subdirectory(idl)
add_subdirectory(common)
add_subdirectory(world)
add_subdirectory(coordinator)
add_subdirectory(agents)
add_subdirectory(tests)
