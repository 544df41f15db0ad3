# Precomputed radiance transfer (src/prt): spherical harmonics and Haar wavelets, diffuse
# shadowed transfer from vismaps, environment projection and the .prt transfer file. Linked by
# the pbrt-prt command and its tests; nothing on the rendering path loads it.
file(GLOB PBRT_PRT_SOURCES CONFIGURE_DEPENDS *.cpp)
add_library(pbrt_prt SHARED ${PBRT_PRT_SOURCES})
target_link_libraries(pbrt_prt PUBLIC pbrt_core pbrt_shading)
target_compile_options(pbrt_prt PRIVATE ${PBRT_WARNING_FLAGS})
set_target_properties(pbrt_prt PROPERTIES OUTPUT_NAME pbrt_prt
  VERSION ${PROJECT_VERSION} SOVERSION ${PBRT_PLUGIN_ABI})
install(TARGETS pbrt_prt LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
