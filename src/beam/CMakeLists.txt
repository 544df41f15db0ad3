# Exact (beam-traced) visibility (src/beam): for each hemicube texel, the exact fraction of it
# that the union of the occluders covers as seen from a vertex. Pure geometry on the core's
# hemicube definitions and Debian's Clipper (libpolyclipping) for the union; no GL, no Embree.
# Linked by the exact_visibility integrator and its tests.
file(GLOB PBRT_BEAM_SOURCES CONFIGURE_DEPENDS *.cpp)
add_library(pbrt_beam SHARED ${PBRT_BEAM_SOURCES})
find_package(PkgConfig REQUIRED)
pkg_check_modules(POLYCLIPPING REQUIRED IMPORTED_TARGET polyclipping)
target_link_libraries(pbrt_beam PUBLIC pbrt_core PRIVATE PkgConfig::POLYCLIPPING)
target_compile_options(pbrt_beam PRIVATE ${PBRT_WARNING_FLAGS})
set_target_properties(pbrt_beam PROPERTIES OUTPUT_NAME pbrt_beam
  VERSION ${PROJECT_VERSION} SOVERSION ${PBRT_PLUGIN_ABI})
install(TARGETS pbrt_beam LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
