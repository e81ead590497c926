# Google Benchmark of the CPU deformation kernels (issue 6): built with everything else so CI
# compiles it, run by hand for numbers (docs/performance-deform.md); ctest only smoke-runs it.
find_package(benchmark REQUIRED)
add_executable(quadface_cpu_bench cpu_deform_bench.cpp)
target_link_libraries(quadface_cpu_bench PRIVATE quadface_engine benchmark::benchmark)
target_compile_definitions(quadface_cpu_bench PRIVATE
    QUADFACE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    QUADFACE_MAKEHUMAN_HEAD="${PROJECT_BINARY_DIR}/heads/makehuman")
add_dependencies(quadface_cpu_bench quadface_default_head)
set_target_properties(quadface_cpu_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
quadface_warnings(quadface_cpu_bench)
if(QUADFACE_BUILD_TESTS)
    # Not a timed test: it only checks that every benchmark runs and verifies its result.
    add_test(NAME cpu_bench_smoke COMMAND quadface_cpu_bench --benchmark_min_time=0.001
        --benchmark_filter=/heads:16/)
    set_tests_properties(cpu_bench_smoke PROPERTIES LABELS bench TIMEOUT 120)
endif()
