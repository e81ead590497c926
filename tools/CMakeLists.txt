# One file per subcommand in tools/quadface/; each registers itself with the dispatcher.
file(GLOB QUADFACE_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/quadface/*.cpp)
add_executable(quadface ${QUADFACE_CLI_SOURCES})
target_link_libraries(quadface PRIVATE quadface_engine nlohmann_json::nlohmann_json)
set_target_properties(quadface PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_compile_definitions(quadface PRIVATE
    QUADFACE_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/scenes"
    QUADFACE_DEFAULT_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
quadface_warnings(quadface)
