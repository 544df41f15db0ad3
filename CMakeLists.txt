cmake_minimum_required(VERSION 3.20)
project(pbrt_vis VERSION 0.1.0 LANGUAGES CXX)

# A pbrt-style renderer whose plugins precompute visibility. See docs/architecture.md.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()

include(GNUInstallDirs)

# The plugin ABI: bump when an interface in src/core/plugin/plugin.h changes incompatibly.
set(PBRT_PLUGIN_ABI 5)
set(PBRT_PLUGIN_SUBDIR "pbrt/plugins")

# Build tree mirrors the install tree (bin/, lib/, lib/pbrt/plugins/) so that pbrt finds its
# plugins relative to its own executable in both.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(PBRT_PLUGIN_OUTPUT_DIR ${CMAKE_BINARY_DIR}/lib/${PBRT_PLUGIN_SUBDIR})

option(PBRT_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
set(PBRT_WARNING_FLAGS -Wall -Wextra -Wpedantic -Wno-missing-field-initializers)
if(PBRT_WARNINGS_AS_ERRORS)
  list(APPEND PBRT_WARNING_FLAGS -Werror)
endif()

find_package(glm REQUIRED)
find_package(OpenEXR 3 REQUIRED)
find_package(embree 3 REQUIRED)
find_package(TBB REQUIRED)
find_package(assimp REQUIRED)
find_package(Threads REQUIRED)
find_package(PNG REQUIRED)

include(cmake/PbrtPlugin.cmake)

add_subdirectory(src/core)
add_subdirectory(src/shading)
add_subdirectory(src/prt)
add_subdirectory(src/bake)
add_subdirectory(src/beam)
add_subdirectory(src/plugins)
add_subdirectory(src/renderers)
add_subdirectory(src/cmd)

# Everything pbrt may load at run time; tests depend on it.
get_property(pbrt_plugin_targets GLOBAL PROPERTY PBRT_ALL_PLUGIN_TARGETS)
add_custom_target(pbrt_all_plugins DEPENDS ${pbrt_plugin_targets})
add_dependencies(pbrt pbrt_all_plugins)

option(PBRT_BUILD_BENCHMARKS "Build pbrt-bench (bench/perf)" ON)
if(PBRT_BUILD_BENCHMARKS)
  add_subdirectory(bench/perf)
endif()

# libFuzzer targets for the scene parser and the vismap decoder (fuzz/, scripts/fuzz.sh); clang
# only. Build just them with `cmake --build <dir> --target pbrt_fuzzers`.
option(PBRT_BUILD_FUZZERS "Build the libFuzzer targets in fuzz/ (needs clang)" OFF)
if(PBRT_BUILD_FUZZERS)
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    add_subdirectory(fuzz)
  else()
    message(WARNING "PBRT_BUILD_FUZZERS needs clang (libFuzzer); "
      "${CMAKE_CXX_COMPILER_ID} cannot build the fuzz targets: they are left out")
  endif()
endif()

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()

# CMake package for plugins written outside this tree (find_package(pbrt)).
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/pbrtConfig.cmake.in
  ${CMAKE_BINARY_DIR}/pbrtConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pbrt)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/pbrtConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY ExactVersion)
install(FILES ${CMAKE_BINARY_DIR}/pbrtConfig.cmake ${CMAKE_BINARY_DIR}/pbrtConfigVersion.cmake
  cmake/PbrtPlugin.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pbrt)
install(EXPORT pbrtTargets NAMESPACE pbrt:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pbrt)
install(DIRECTORY scenes/ DESTINATION ${CMAKE_INSTALL_DATADIR}/pbrt/scenes)
