# The application layer (DESIGN.md "Layout"; issue 17): between the engine and its front ends
# (tools/quadface, tools/serve). It owns what both front ends do with the engine: the Scene (head,
# neutral face, FDT library, affect tables, name -> blend), one serialiser per report, job files,
# frame patterns, progress, interruption, image sequences and the user jobs. Nothing here knows a
# command-line flag or an HTTP parameter: errors name the problem, the front end adds its flag.
file(GLOB QUADFACE_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(quadface_app STATIC ${QUADFACE_APP_SOURCES})
target_include_directories(quadface_app
    PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
    # io/json_file.hpp: the engine's JSON reader, shared by every file format.
    PRIVATE ${PROJECT_SOURCE_DIR}/engine/src)
target_link_libraries(quadface_app
    PUBLIC quadface_engine nlohmann_json::nlohmann_json
    PRIVATE Threads::Threads)
quadface_warnings(quadface_app)
set_target_properties(quadface_app PROPERTIES UNITY_BUILD ${QUADFACE_UNITY_BUILD})
