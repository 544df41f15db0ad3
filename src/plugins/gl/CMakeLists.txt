# pbrt_gl: the GL support library shared by every GL plugin (headless contexts through EGL or
# OSMesa, a per-context GL function table, shader and framebuffer helpers). See gl_context.h.
# A static PIC library that GL plugins link privately:
#   pbrt_add_plugin(<category> <name> SOURCES ... LIBRARIES pbrt_gl)
# and then #include "gl/gl_context.h" / "gl/gl_util.h". Neither libGL/libOpenGL nor libEGL or
# libOSMesa is linked: the back ends are opened with dlopen at run time.

# The GL loader is generated at build time by glad 2 (Debian package python3-glad): the C
# generator with --mx, so each context has its own table (GladGLContext). --reproducible uses
# the specification bundled with glad (no network).
find_program(PBRT_GLAD_EXECUTABLE NAMES glad
  DOC "glad 2 GL loader generator (Debian package python3-glad)")
if(NOT PBRT_GLAD_EXECUTABLE)
  message(FATAL_ERROR "glad (the GL loader generator) was not found: install the Debian package "
    "python3-glad (scripts/install-deps.sh) or set PBRT_GLAD_EXECUTABLE")
endif()
execute_process(COMMAND ${PBRT_GLAD_EXECUTABLE} --help
  OUTPUT_VARIABLE pbrt_glad_help ERROR_QUIET RESULT_VARIABLE pbrt_glad_rc)
if(NOT pbrt_glad_rc EQUAL 0 OR NOT pbrt_glad_help MATCHES "--reproducible")
  message(FATAL_ERROR "${PBRT_GLAD_EXECUTABLE} is not glad 2 (python3-glad 2.x is needed)")
endif()

find_path(PBRT_EGL_INCLUDE_DIR EGL/eglext.h DOC "EGL headers (Debian package libegl-dev)")
find_path(PBRT_OSMESA_INCLUDE_DIR GL/osmesa.h DOC "OSMesa header (Debian package libosmesa6-dev)")
if(NOT PBRT_EGL_INCLUDE_DIR OR NOT PBRT_OSMESA_INCLUDE_DIR)
  message(FATAL_ERROR "EGL/eglext.h or GL/osmesa.h not found: install libegl-dev and "
    "libosmesa6-dev (scripts/install-deps.sh)")
endif()

# meshoptimizer builds the meshlets the hemicube renderer culls per face (Debian package
# libmeshoptimizer-dev).
find_package(meshoptimizer QUIET CONFIG)
if(NOT meshoptimizer_FOUND)
  message(FATAL_ERROR "meshoptimizer was not found: install the Debian package "
    "libmeshoptimizer-dev (scripts/install-deps.sh) or set meshoptimizer_DIR")
endif()

set(PBRT_GLAD_API "gl:core=4.5")
set(PBRT_GLAD_EXTENSIONS "GL_KHR_debug")
set(glad_dir ${CMAKE_BINARY_DIR}/generated/glad)
set(glad_outputs ${glad_dir}/include/glad/gl.h ${glad_dir}/include/KHR/khrplatform.h
  ${glad_dir}/src/gl.c)
add_custom_command(OUTPUT ${glad_outputs}
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${glad_dir}
  COMMAND ${PBRT_GLAD_EXECUTABLE} --api ${PBRT_GLAD_API} --extensions ${PBRT_GLAD_EXTENSIONS}
    --out-path ${glad_dir} --quiet --reproducible c --mx
  DEPENDS ${PBRT_GLAD_EXECUTABLE} ${CMAKE_CURRENT_LIST_FILE}
  COMMENT "Generating the GL loader with glad (${PBRT_GLAD_API}, multi-context)"
  VERBATIM)
# glad's C is compiled as C++ (the project enables only CXX); it is warning-free under the
# project's flags.
set_source_files_properties(${glad_dir}/src/gl.c PROPERTIES LANGUAGE CXX GENERATED ON)

add_library(pbrt_gl STATIC gl_context.cpp gl_util.cpp gl_hemicube.cpp gl_hemicube_integrator.cpp gl_mesh_image.cpp
  ${glad_dir}/src/gl.c)
target_include_directories(pbrt_gl
  PUBLIC ${PROJECT_SOURCE_DIR}/src/plugins ${glad_dir}/include
  PRIVATE ${PBRT_EGL_INCLUDE_DIR} ${PBRT_OSMESA_INCLUDE_DIR})
target_link_libraries(pbrt_gl PUBLIC pbrt_core PRIVATE ${CMAKE_DL_LIBS} Threads::Threads
  meshoptimizer::meshoptimizer)
target_compile_options(pbrt_gl PRIVATE ${PBRT_WARNING_FLAGS})
# Linked into MODULE plugins built with hidden visibility: keep its symbols inside each one.
set_target_properties(pbrt_gl PROPERTIES POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
