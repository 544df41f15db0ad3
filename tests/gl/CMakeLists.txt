# The GL support library (src/plugins/gl): contexts through EGL and OSMesa, exact rendering,
# back-end choice and failure reports. Needs Mesa (llvmpipe) or a GL driver, no display.
add_executable(gl_tests gl_context_test.cpp)
target_link_libraries(gl_tests PRIVATE pbrt_gl GTest::gtest GTest::gtest_main)
target_compile_options(gl_tests PRIVATE ${PBRT_WARNING_FLAGS})
target_compile_definitions(gl_tests PRIVATE
  PBRT_GL_TEST_NOT_A_LIBRARY="${CMAKE_CURRENT_SOURCE_DIR}/gl_context_test.cpp")
# One process per test case: each back end's tests also pass alone.
gtest_discover_tests(gl_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)

# The hemicube renderer's per-face culling: culled maps byte for byte equal to drawing every
# triangle (the bunny from the shared scenes, skipped if missing unless PBRT_REQUIRE_ALL; synthetic boundary cases).
add_executable(gl_hemicube_tests gl_hemicube_test.cpp)
target_link_libraries(gl_hemicube_tests PRIVATE pbrt_gl GTest::gtest GTest::gtest_main)
target_compile_options(gl_hemicube_tests PRIVATE ${PBRT_WARNING_FLAGS})
target_include_directories(gl_hemicube_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(gl_hemicube_tests PRIVATE
  PBRT_SHARED_SCENES_DIR="${PBRT_SHARED_SCENES_DIR}")
gtest_discover_tests(gl_hemicube_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# The mesh image renderer (opengl_prt's rasterizer): every pixel of per-vertex colours drawn
# through a perspective view against rays from the perspective camera plugin itself, on EGL
# and OSMesa.
add_executable(gl_mesh_image_tests gl_mesh_image_test.cpp)
target_link_libraries(gl_mesh_image_tests PRIVATE pbrt_gl GTest::gtest GTest::gtest_main)
target_compile_options(gl_mesh_image_tests PRIVATE ${PBRT_WARNING_FLAGS})
target_include_directories(gl_mesh_image_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(gl_mesh_image_tests PRIVATE
  PBRT_BUILTIN_PLUGIN_DIR="${PBRT_PLUGIN_OUTPUT_DIR}")
add_dependencies(gl_mesh_image_tests pbrt_camera_perspective)
gtest_discover_tests(gl_mesh_image_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
