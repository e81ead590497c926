# One libFuzzer executable per tests/fuzz/*_fuzz.cpp (seed corpora in corpus/<name>/, run by
# tools/fuzz-smoke.sh). Only built with -DQUADFACE_FUZZ=ON and clang.
file(GLOB QUADFACE_FUZZ_TARGETS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzz.cpp)
foreach(source ${QUADFACE_FUZZ_TARGETS})
    get_filename_component(name ${source} NAME_WE)
    add_executable(${name} ${source})
    target_link_libraries(${name} PRIVATE quadface_app)
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/engine/src)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
    quadface_warnings(${name})
endforeach()
