# libFuzzer targets (clang only; configured with -DPBRT_BUILD_FUZZERS=ON, see scripts/fuzz.sh and
# docs/reliability.md, "Fuzzing and sanitizers").
#
# The core is compiled a second time, as the static library pbrt_core_fuzz, with the fuzzer's
# coverage instrumentation and AddressSanitizer + UndefinedBehaviorSanitizer, so that coverage
# guides the fuzzer through the parser and decoder themselves and any memory or UB error in
# them is a crash. Every UB report aborts (-fno-sanitize-recover), so the fuzzer stops on it.
set(PBRT_FUZZ_COMPILE_FLAGS
  -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
  -fno-omit-frame-pointer -g)
set(PBRT_FUZZ_LINK_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)

file(GLOB_RECURSE pbrt_core_fuzz_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/core/*.cpp)
add_library(pbrt_core_fuzz STATIC ${pbrt_core_fuzz_sources})
target_include_directories(pbrt_core_fuzz PUBLIC
  ${PROJECT_SOURCE_DIR}/src ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(pbrt_core_fuzz
  PUBLIC glm::glm Threads::Threads OpenEXR::OpenEXR TBB::tbb assimp::assimp PNG::PNG
         ${CMAKE_DL_LIBS})
target_compile_options(pbrt_core_fuzz PRIVATE ${PBRT_FUZZ_COMPILE_FLAGS})
target_compile_definitions(pbrt_core_fuzz PRIVATE
  PBRT_PLUGIN_SUBDIR="${PBRT_PLUGIN_SUBDIR}"
  PBRT_INSTALL_LIBDIR="${CMAKE_INSTALL_LIBDIR}")

# Each target is one file fuzz/<name>.cpp defining LLVMFuzzerTestOneInput.
set(PBRT_FUZZ_TARGETS fuzz_scene_parser fuzz_vismap_decoder fuzz_scene_geometry)
foreach(name ${PBRT_FUZZ_TARGETS})
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE pbrt_core_fuzz)
  target_compile_options(${name} PRIVATE ${PBRT_FUZZ_COMPILE_FLAGS})
  target_link_options(${name} PRIVATE ${PBRT_FUZZ_LINK_FLAGS})
endforeach()
add_custom_target(pbrt_fuzzers DEPENDS ${PBRT_FUZZ_TARGETS})
