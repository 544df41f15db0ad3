add_executable(pbrt pbrt.cpp plugin_docs.cpp)
target_link_libraries(pbrt PRIVATE pbrt_core pbrt_shading)
target_compile_options(pbrt PRIVATE ${PBRT_WARNING_FLAGS})
set_target_properties(pbrt PROPERTIES
  BUILD_RPATH "$ORIGIN/../lib"
  INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS pbrt RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

add_executable(pbrt-vismap pbrt_vismap.cpp)
target_link_libraries(pbrt-vismap PRIVATE pbrt_core)
target_compile_options(pbrt-vismap PRIVATE ${PBRT_WARNING_FLAGS})
set_target_properties(pbrt-vismap PROPERTIES
  BUILD_RPATH "$ORIGIN/../lib"
  INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS pbrt-vismap RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

add_executable(pbrt-image pbrt_image.cpp)
target_link_libraries(pbrt-image PRIVATE pbrt_core)
target_compile_options(pbrt-image PRIVATE ${PBRT_WARNING_FLAGS})
set_target_properties(pbrt-image PROPERTIES
  BUILD_RPATH "$ORIGIN/../lib"
  INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS pbrt-image RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

add_executable(pbrt-prt pbrt_prt.cpp)
target_link_libraries(pbrt-prt PRIVATE pbrt_prt)
target_compile_options(pbrt-prt PRIVATE ${PBRT_WARNING_FLAGS})
set_target_properties(pbrt-prt PROPERTIES
  BUILD_RPATH "$ORIGIN/../lib"
  INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS pbrt-prt RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

add_executable(pbrt-bake pbrt_bake.cpp)
target_link_libraries(pbrt-bake PRIVATE pbrt_bake)
target_compile_options(pbrt-bake PRIVATE ${PBRT_WARNING_FLAGS})
set_target_properties(pbrt-bake PROPERTIES
  BUILD_RPATH "$ORIGIN/../lib"
  INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS pbrt-bake RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
