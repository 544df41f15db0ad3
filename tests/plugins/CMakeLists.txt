# Plugins used only by tests, built into their own directory (not the plugin directory), so
# that they appear only where a test puts them on PBRT_PLUGIN_PATH.
set(PBRT_TEST_PLUGIN_DIR ${CMAKE_BINARY_DIR}/tests/plugin_modules)
set(PBRT_TEST_PLUGIN_DIR ${PBRT_TEST_PLUGIN_DIR} PARENT_SCOPE)
set(PBRT_UNSAFE_MODULE_DIR ${CMAKE_BINARY_DIR}/tests/unsafe_modules)
set(PBRT_UNSAFE_MODULE_DIR ${PBRT_UNSAFE_MODULE_DIR} PARENT_SCOPE)

function(pbrt_add_test_plugin category name source)
  set(target pbrt_${category}_${name})
  add_library(${target} MODULE modules/${source})
  target_link_libraries(${target} PRIVATE pbrt_core)
  target_compile_options(${target} PRIVATE ${PBRT_WARNING_FLAGS})
  set_target_properties(${target} PROPERTIES PREFIX "" OUTPUT_NAME ${target}
    LIBRARY_OUTPUT_DIRECTORY ${PBRT_TEST_PLUGIN_DIR} CXX_VISIBILITY_PRESET hidden)
endfunction()

pbrt_add_test_plugin(camera test_needs_special needs_special_camera.cpp)
pbrt_add_test_plugin(sampler test_special special_sampler.cpp)
pbrt_add_test_plugin(film test_old_version old_version_film.cpp)

# Named like a film plugin, but placed outside every plugin directory.
add_library(pbrt_film_evil MODULE modules/marker_film.cpp)
set_target_properties(pbrt_film_evil PROPERTIES PREFIX "" OUTPUT_NAME pbrt_film_evil
  LIBRARY_OUTPUT_DIRECTORY ${PBRT_UNSAFE_MODULE_DIR})
add_library(evil MODULE modules/marker_film.cpp)
set_target_properties(evil PROPERTIES PREFIX "" SUFFIX ".so" OUTPUT_NAME evil
  LIBRARY_OUTPUT_DIRECTORY ${PBRT_UNSAFE_MODULE_DIR})

add_custom_target(test_plugins DEPENDS pbrt_camera_test_needs_special pbrt_sampler_test_special
  pbrt_film_test_old_version pbrt_film_evil evil)
