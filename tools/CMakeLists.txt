# Head importers (tools/import/): MakeHuman through assimp, ICT-FaceKit through our OBJ reader.
find_package(assimp REQUIRED)
file(GLOB QUADFACE_IMPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/import/*.cpp)
add_library(quadface_import STATIC ${QUADFACE_IMPORT_SOURCES})
target_include_directories(quadface_import PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/import)
target_link_libraries(quadface_import PUBLIC quadface_engine PRIVATE assimp::assimp)
quadface_warnings(quadface_import)

# One file per subcommand in tools/quadface/; each registers itself with the dispatcher.
file(GLOB QUADFACE_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/quadface/*.cpp)
add_executable(quadface ${QUADFACE_CLI_SOURCES})
target_link_libraries(quadface PRIVATE quadface_engine quadface_import nlohmann_json::nlohmann_json
    OpenImageIO::OpenImageIO)
set_target_properties(quadface PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_compile_definitions(quadface PRIVATE
    QUADFACE_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/scenes"
    QUADFACE_DEFAULT_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
    QUADFACE_DEFAULT_HEAD_DIR="${PROJECT_BINARY_DIR}/heads/makehuman")
quadface_warnings(quadface)

# The embedded default head is generated into the build tree at build time, never committed
# (DESIGN.md "Heads"): MakeHuman from Debian's assimp-testmodels plus scenes/heads/makehuman.
set(QUADFACE_MAKEHUMAN_HEAD ${PROJECT_BINARY_DIR}/heads/makehuman)
add_custom_command(
    OUTPUT ${QUADFACE_MAKEHUMAN_HEAD}/head.glb ${QUADFACE_MAKEHUMAN_HEAD}/head.json
    COMMAND quadface import makehuman -o ${QUADFACE_MAKEHUMAN_HEAD} --quiet
    DEPENDS quadface ${PROJECT_SOURCE_DIR}/scenes/heads/makehuman/fdp.json
    COMMENT "Importing the MakeHuman head into ${QUADFACE_MAKEHUMAN_HEAD}"
    VERBATIM)
add_custom_target(quadface_default_head ALL
    DEPENDS ${QUADFACE_MAKEHUMAN_HEAD}/head.glb ${QUADFACE_MAKEHUMAN_HEAD}/head.json)
