find_package(GTest REQUIRED)
include(GoogleTest)

set(PBRT_SHARED_SCENES_DIR "${PROJECT_SOURCE_DIR}/../shared/scenes" CACHE PATH
  "The read-only pbrt scenes shared with the project")

file(GLOB core_test_sources CONFIGURE_DEPENDS core/*_test.cpp)
add_executable(core_tests ${core_test_sources})
target_link_libraries(core_tests PRIVATE pbrt_core GTest::gtest GTest::gtest_main)
target_compile_options(core_tests PRIVATE ${PBRT_WARNING_FLAGS})
# tests/support: the closed-form references (the test oracle), shared by the test suites.
target_include_directories(core_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(core_tests PRIVATE
  PBRT_SHARED_SCENES_DIR="${PBRT_SHARED_SCENES_DIR}"
  PBRT_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  PBRT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Labels (core, pipeline, cli) pick the subset scripts/sanitize.sh --subset runs.
gtest_discover_tests(core_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS core)

# The shading library (src/shading): BSDFs, warps, lights, textures, spectra and materials.
file(GLOB shading_test_sources CONFIGURE_DEPENDS shading/*_test.cpp)
add_executable(shading_tests ${shading_test_sources})
target_link_libraries(shading_tests PRIVATE pbrt_shading pbrt_core GTest::gtest GTest::gtest_main)
target_compile_options(shading_tests PRIVATE ${PBRT_WARNING_FLAGS})
gtest_discover_tests(shading_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS core)

add_subdirectory(plugins)

# Plugin loading, the loader, and whole renders through the real plugins.
file(GLOB pipeline_test_sources CONFIGURE_DEPENDS plugins/*_test.cpp integration/*_test.cpp)
add_executable(pipeline_tests ${pipeline_test_sources})
target_link_libraries(pipeline_tests PRIVATE pbrt_core GTest::gtest GTest::gtest_main)
target_compile_options(pipeline_tests PRIVATE ${PBRT_WARNING_FLAGS})
target_include_directories(pipeline_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(pipeline_tests PRIVATE
  PBRT_SHARED_SCENES_DIR="${PBRT_SHARED_SCENES_DIR}"
  PBRT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  PBRT_BUILTIN_PLUGIN_DIR="${PBRT_PLUGIN_OUTPUT_DIR}"
  PBRT_TEST_PLUGIN_DIR="${PBRT_TEST_PLUGIN_DIR}"
  PBRT_UNSAFE_MODULE_DIR="${PBRT_UNSAFE_MODULE_DIR}")
# The tests load the real plugins and the test modules at run time.
add_dependencies(pipeline_tests test_plugins pbrt_all_plugins)
gtest_discover_tests(pipeline_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS pipeline)

# A plugin built outside the tree against the installed package, loaded into installed pbrt.
add_test(NAME external_plugin
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/external_plugin/run_test.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(external_plugin PROPERTIES TIMEOUT 300)

# The command line, through the real executable.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME cli COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli.py)
set_tests_properties(cli PROPERTIES TIMEOUT 300 LABELS cli ENVIRONMENT
  "PBRT=$<TARGET_FILE:pbrt>;PBRT_SOURCE_DIR=${PROJECT_SOURCE_DIR};PBRT_SHARED_SCENES_DIR=${PBRT_SHARED_SCENES_DIR}")

# Culling in the visibility integrator: the maps of culled runs equal those of traced ones.
add_test(NAME cli_culling COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_culling.py)
set_tests_properties(cli_culling PROPERTIES TIMEOUT 900 LABELS cli ENVIRONMENT
  "PBRT=$<TARGET_FILE:pbrt>;PBRT_SOURCE_DIR=${PROJECT_SOURCE_DIR};PBRT_SHARED_SCENES_DIR=${PBRT_SHARED_SCENES_DIR}")

# Occlusion culling in exact_visibility: the exact fractions of the bunny's and the killeroo's
# vertices equal those of the union of every occluder (1e-12).
add_test(NAME cli_exact_culling COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_exact_culling.py)
set_tests_properties(cli_exact_culling PROPERTIES TIMEOUT 900 LABELS cli ENVIRONMENT
  "PBRT=$<TARGET_FILE:pbrt>;PBRT_SOURCE_DIR=${PROJECT_SOURCE_DIR};PBRT_SHARED_SCENES_DIR=${PBRT_SHARED_SCENES_DIR}")

# The command line as a user meets it: subcommand help, progress, messages, signals.
add_test(NAME cli_usability COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_usability.py)
set_tests_properties(cli_usability PROPERTIES TIMEOUT 300 LABELS cli ENVIRONMENT
  "PBRT=$<TARGET_FILE:pbrt>;PBRT_SOURCE_DIR=${PROJECT_SOURCE_DIR};PBRT_SHARED_SCENES_DIR=${PBRT_SHARED_SCENES_DIR}")

add_test(NAME cli_vismaps COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_vismaps.py)
set_tests_properties(cli_vismaps PROPERTIES TIMEOUT 600 LABELS cli ENVIRONMENT
  "PBRT=$<TARGET_FILE:pbrt>;PBRT_VISMAP=$<TARGET_FILE:pbrt-vismap>;PBRT_SOURCE_DIR=${PROJECT_SOURCE_DIR};PBRT_SHARED_SCENES_DIR=${PBRT_SHARED_SCENES_DIR}")

# Frames placed on surfaces by hand, frame ranges that select nothing, sequences with no frame.
add_test(NAME cli_layers COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_layers.py)
set_tests_properties(cli_layers PROPERTIES TIMEOUT 60 LABELS cli ENVIRONMENT
  "PBRT_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
# Debian's python3, where python3-numpy is installed (scripts/install-deps.sh), for the tests of
# the Python reader; another python3 first on the PATH may lack numpy.
find_program(PBRT_DEBIAN_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT PBRT_DEBIAN_PYTHON)
  set(PBRT_DEBIAN_PYTHON ${Python3_EXECUTABLE})
endif()
add_test(NAME cli_bundles COMMAND ${PBRT_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_bundles.py)
set_tests_properties(cli_bundles PROPERTIES TIMEOUT 900 LABELS cli ENVIRONMENT
  "PBRT=$<TARGET_FILE:pbrt>;PBRT_VISMAP=$<TARGET_FILE:pbrt-vismap>;PBRT_PRT=$<TARGET_FILE:pbrt-prt>;PBRT_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
# pbrt-bake: closed forms, round trips of PLY, OBJ and glTF, the bunny against pbrt.
add_test(NAME cli_bake COMMAND ${PBRT_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_bake.py)
set_tests_properties(cli_bake PROPERTIES TIMEOUT 900 LABELS cli ENVIRONMENT
  "PBRT=$<TARGET_FILE:pbrt>;PBRT_BAKE=$<TARGET_FILE:pbrt-bake>;PBRT_VISMAP=$<TARGET_FILE:pbrt-vismap>;PBRT_SOURCE_DIR=${PROJECT_SOURCE_DIR};PBRT_SHARED_SCENES_DIR=${PBRT_SHARED_SCENES_DIR}")
add_test(NAME cli_beams COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_beams.py)
set_tests_properties(cli_beams PROPERTIES TIMEOUT 600 LABELS cli ENVIRONMENT
  "PBRT=$<TARGET_FILE:pbrt>;PBRT_VISMAP=$<TARGET_FILE:pbrt-vismap>;PBRT_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
add_test(NAME cli_frames COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_frames.py)
set_tests_properties(cli_frames PROPERTIES TIMEOUT 600 LABELS cli ENVIRONMENT
  "PBRT=$<TARGET_FILE:pbrt>;PBRT_VISMAP=$<TARGET_FILE:pbrt-vismap>;PBRT_SOURCE_DIR=${PROJECT_SOURCE_DIR};PBRT_SHARED_SCENES_DIR=${PBRT_SHARED_SCENES_DIR}")

# docs/performance.md and docs/bake.md against bench/results/performance.json (generated docs
# are rewritten by bench/performance_report.py, never by hand).
add_test(NAME docs_generated COMMAND ${Python3_EXECUTABLE}
  ${PROJECT_SOURCE_DIR}/bench/performance_report.py --check)
set_tests_properties(docs_generated PROPERTIES TIMEOUT 60 LABELS cli)
# docs/accuracy.md, docs/exact.md, docs/hardware.md and the marked regions of docs/vismaps.md,
# docs/prt.md, docs/shading.md, docs/hemicube.md, docs/reliability.md and docs/cluster.md against
# bench/results/ (accuracy.csv, what bench/hard_cases.py, bench/hardware.py and
# bench/doc_figures.py captured, prt_accuracy.json, shading_convergence.json): bench/report.py
# --check regenerates the text only (no test or render is run) and fails on any difference.
add_test(NAME docs_generated_report COMMAND ${PBRT_DEBIAN_PYTHON}
  ${PROJECT_SOURCE_DIR}/bench/report.py --check)
set_tests_properties(docs_generated_report PROPERTIES TIMEOUT 60 LABELS cli)

# The README's and docs' claims against the files and tests they describe.
add_test(NAME cli_claims COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_claims.py)
set_tests_properties(cli_claims PROPERTIES TIMEOUT 60 LABELS cli ENVIRONMENT
  "PBRT_SOURCE_DIR=${PROJECT_SOURCE_DIR};PBRT_SHARED_SCENES_DIR=${PBRT_SHARED_SCENES_DIR}")

# The maps of a fixed set of runs, byte for byte, against tests/golden/maps.sha256 (what a
# refactoring keeps identical; --record rewrites the sums for an intended change).
add_test(NAME cli_golden COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/golden/test_golden.py)
set_tests_properties(cli_golden PROPERTIES TIMEOUT 600 LABELS cli ENVIRONMENT
  "PBRT=$<TARGET_FILE:pbrt>;PBRT_SOURCE_DIR=${PROJECT_SOURCE_DIR};PBRT_SHARED_SCENES_DIR=${PBRT_SHARED_SCENES_DIR}")

# Malformed scenes (tests/data/malformed/) and damaged vismaps: exit 1 with a located error.
add_test(NAME cli_malformed COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_malformed.py)
set_tests_properties(cli_malformed PROPERTIES TIMEOUT 600 LABELS cli ENVIRONMENT
  "PBRT=$<TARGET_FILE:pbrt>;PBRT_VISMAP=$<TARGET_FILE:pbrt-vismap>;PBRT_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
add_subdirectory(gl)

# The shading plugins on the real scenes, rendered small.
add_test(NAME cli_shading COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_shading.py)
set_tests_properties(cli_shading PROPERTIES TIMEOUT 600 LABELS cli ENVIRONMENT
  "PBRT=$<TARGET_FILE:pbrt>;PBRT_IMAGE=$<TARGET_FILE:pbrt-image>;PBRT_PRT=$<TARGET_FILE:pbrt-prt>;PBRT_SOURCE_DIR=${PROJECT_SOURCE_DIR};PBRT_SHARED_SCENES_DIR=${PBRT_SHARED_SCENES_DIR}")

add_test(NAME cli_reliability COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_reliability.py)
set_tests_properties(cli_reliability PROPERTIES TIMEOUT 600 LABELS cli ENVIRONMENT
  "PBRT=$<TARGET_FILE:pbrt>;PBRT_VISMAP=$<TARGET_FILE:pbrt-vismap>;PBRT_SOURCE_DIR=${PROJECT_SOURCE_DIR}")

add_test(NAME cli_hardware COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_hardware.py)
set_tests_properties(cli_hardware PROPERTIES TIMEOUT 900 LABELS cli ENVIRONMENT
  "PBRT=$<TARGET_FILE:pbrt>;PBRT_VISMAP=$<TARGET_FILE:pbrt-vismap>;PBRT_SOURCE_DIR=${PROJECT_SOURCE_DIR}")

# A short fuzz run: builds the libFuzzer targets with clang into build-fuzz/ (fuzz/), replays
# fuzz/regressions/, then fuzzes each target for 20 s. Skipped (exit 77) where clang++ or its
# libFuzzer runtime is missing. The timeout covers a clean clang build of the core on 2 cores.
add_test(NAME fuzz_short
  COMMAND ${PROJECT_SOURCE_DIR}/scripts/fuzz.sh --seconds 20 --skip-code 77)
set_tests_properties(fuzz_short PROPERTIES TIMEOUT 1200 SKIP_RETURN_CODE 77 LABELS fuzz
  ENVIRONMENT "PBRT_SHARED_SCENES_DIR=${PBRT_SHARED_SCENES_DIR}")

# Precomputed radiance transfer (src/prt): spherical harmonics, Haar wavelets, transfer from
# vismaps, environment projection and the .prt file.
file(GLOB prt_test_sources CONFIGURE_DEPENDS prt/*_test.cpp)
add_executable(prt_tests ${prt_test_sources})
target_link_libraries(prt_tests PRIVATE pbrt_prt pbrt_shading pbrt_core GTest::gtest GTest::gtest_main)
target_compile_options(prt_tests PRIVATE ${PBRT_WARNING_FLAGS})
target_include_directories(prt_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(prt_tests PRIVATE
  PBRT_SHARED_SCENES_DIR="${PBRT_SHARED_SCENES_DIR}")
gtest_discover_tests(prt_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS core)

# Exact (beam-traced) visibility (src/beam): polygon integrals, unions, closed forms.
file(GLOB beam_test_sources CONFIGURE_DEPENDS beam/*_test.cpp)
add_executable(beam_tests ${beam_test_sources})
target_link_libraries(beam_tests PRIVATE pbrt_beam pbrt_core GTest::gtest GTest::gtest_main)
target_compile_options(beam_tests PRIVATE ${PBRT_WARNING_FLAGS})
target_include_directories(beam_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
gtest_discover_tests(beam_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS core)

add_test(NAME cli_cluster COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cluster.py)
set_tests_properties(cli_cluster PROPERTIES TIMEOUT 600 LABELS cli ENVIRONMENT
  "PBRT=$<TARGET_FILE:pbrt>;PBRT_VISMAP=$<TARGET_FILE:pbrt-vismap>;PBRT_SOURCE_DIR=${PROJECT_SOURCE_DIR}")

# A real single-node Slurm (slurm-wlm, munge) on loopback running a four-shard job array of
# scripts/slurm-sequence.sh; exit 77 (skipped, with the reason) where a prerequisite is missing
# (a failure under PBRT_REQUIRE_ALL).
add_test(NAME cluster_slurm
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cluster/test_slurm.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(cluster_slurm PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77 LABELS cli RUN_SERIAL TRUE)
