add_executable(pbrt pbrt.cpp plugin_docs.cpp)
target_link_libraries(pbrt PRIVATE pbrt_core)
target_compile_options(pbrt PRIVATE ${PBRT_WARNING_FLAGS})
set_target_properties(pbrt PROPERTIES
  BUILD_RPATH "$ORIGIN/../lib"
  INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS pbrt RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
