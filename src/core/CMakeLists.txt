# The core: parser, scene builder, parameters, transforms, geometry, plugin interfaces and
# loader, images, errors, progress. It includes no GL or Embree header.
configure_file(version.h.in ${CMAKE_BINARY_DIR}/generated/core/version.h @ONLY)

file(GLOB_RECURSE PBRT_CORE_SOURCES CONFIGURE_DEPENDS *.cpp)
add_library(pbrt_core SHARED ${PBRT_CORE_SOURCES})
target_include_directories(pbrt_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
  $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/generated>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/pbrt>)
target_link_libraries(pbrt_core
  PUBLIC glm::glm Threads::Threads
  PRIVATE OpenEXR::OpenEXR TBB::tbb assimp::assimp PNG::PNG ${CMAKE_DL_LIBS})
target_compile_options(pbrt_core PRIVATE ${PBRT_WARNING_FLAGS})
target_compile_definitions(pbrt_core PRIVATE
  PBRT_PLUGIN_SUBDIR="${PBRT_PLUGIN_SUBDIR}"
  PBRT_INSTALL_LIBDIR="${CMAKE_INSTALL_LIBDIR}")
set_target_properties(pbrt_core PROPERTIES OUTPUT_NAME pbrt_core
  VERSION ${PROJECT_VERSION} SOVERSION ${PBRT_PLUGIN_ABI}
  EXPORT_NAME core)

install(TARGETS pbrt_core EXPORT pbrtTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ./ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/pbrt/core
  FILES_MATCHING PATTERN "*.h")
install(FILES ${CMAKE_BINARY_DIR}/generated/core/version.h
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/pbrt/core)
