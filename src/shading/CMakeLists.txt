# The shading library: spectra, textures, materials and BSDFs, lights, the shading scene and
# the direct-lighting estimators. Linked only by the integrators that shade (and by the pbrt
# command for the reference of its tables); the visibility path never loads it.
file(GLOB PBRT_SHADING_SOURCES CONFIGURE_DEPENDS *.cpp)
add_library(pbrt_shading SHARED ${PBRT_SHADING_SOURCES})
target_link_libraries(pbrt_shading PUBLIC pbrt_core)
target_compile_options(pbrt_shading PRIVATE ${PBRT_WARNING_FLAGS})
set_target_properties(pbrt_shading PROPERTIES OUTPUT_NAME pbrt_shading
  VERSION ${PROJECT_VERSION} SOVERSION ${PBRT_PLUGIN_ABI})
install(TARGETS pbrt_shading LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
