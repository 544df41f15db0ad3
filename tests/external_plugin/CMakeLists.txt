# A plugin written outside the pbrt tree: built against an installed pbrt with find_package.
cmake_minimum_required(VERSION 3.20)
project(pbrt_external_plugin LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(pbrt REQUIRED)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/plugins)
pbrt_add_plugin(film counting SOURCES counting_film.cpp)
