# pbrt-bench: the performance benchmarks (docs/performance.md; run by bench/performance.py).
# It links Embree and the GL support library directly, for the bare loops and baselines that
# the pipeline is measured against.
add_executable(pbrt-bench pbrt_bench.cpp pbrt_bench_gl.cpp)
target_link_libraries(pbrt-bench PRIVATE pbrt_core pbrt_gl embree TBB::tbb)
target_compile_options(pbrt-bench PRIVATE ${PBRT_WARNING_FLAGS})
set_target_properties(pbrt-bench PROPERTIES BUILD_RPATH "$ORIGIN/../lib")
add_dependencies(pbrt-bench pbrt_all_plugins)
