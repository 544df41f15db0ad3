# pbrt_add_plugin(<category> <name> SOURCES ... [LIBRARIES ...])
#
# Builds one plugin module, named pbrt_<category>_<name>.so, into the plugin directory.
# Used by this tree and, through find_package(pbrt), by plugins written outside it.
function(pbrt_add_plugin category name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES" ${ARGN})
  set(valid_categories sampler camera integrator film renderer accelerator)
  if(NOT category IN_LIST valid_categories)
    message(FATAL_ERROR "pbrt_add_plugin: unknown category '${category}'")
  endif()
  set(target pbrt_${category}_${name})
  add_library(${target} MODULE ${ARG_SOURCES})
  if(TARGET pbrt_core)
    target_link_libraries(${target} PRIVATE pbrt_core ${ARG_LIBRARIES})
  else()
    target_link_libraries(${target} PRIVATE pbrt::core ${ARG_LIBRARIES})
  endif()
  set_target_properties(${target} PROPERTIES PREFIX "" OUTPUT_NAME ${target}
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  if(DEFINED PBRT_PLUGIN_OUTPUT_DIR)
    set_target_properties(${target} PROPERTIES
      LIBRARY_OUTPUT_DIRECTORY ${PBRT_PLUGIN_OUTPUT_DIR}
      BUILD_RPATH "$ORIGIN/../.."
      INSTALL_RPATH "$ORIGIN/../..")
    target_compile_options(${target} PRIVATE ${PBRT_WARNING_FLAGS})
    install(TARGETS ${target} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/${PBRT_PLUGIN_SUBDIR})
    set_property(GLOBAL APPEND PROPERTY PBRT_ALL_PLUGIN_TARGETS ${target})
  endif()
endfunction()
