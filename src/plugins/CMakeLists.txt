# One module per plugin; see cmake/PbrtPlugin.cmake.
foreach(dir gl samplers cameras integrators films accelerators)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
