# Head importers (tools/import/): MakeHuman through assimp, ICT-FaceKit through our OBJ reader.
find_package(assimp REQUIRED)
file(GLOB QUADFACE_IMPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/import/*.cpp)
add_library(quadface_import STATIC ${QUADFACE_IMPORT_SOURCES})
target_include_directories(quadface_import PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/import)
# OpenSSL's libcrypto: SHA-256 of the head sources (the HTTP library links it already).
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
# Eigen: the PCA of ICT-FaceKit's identities (issue 19).
target_link_libraries(quadface_import PUBLIC quadface_engine PRIVATE assimp::assimp
    OpenSSL::Crypto Eigen3::Eigen)
quadface_warnings(quadface_import)
set_target_properties(quadface_import PROPERTIES UNITY_BUILD ${QUADFACE_UNITY_BUILD})

# quadface serve (tools/serve/): request handling, render worker and the cpp-httplib front end.
# Debian's cpp-httplib is a compiled library whose header must see the same feature macros
# (OpenSSL, zlib, brotli) as the library was built with: pkg-config supplies them.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
file(GLOB QUADFACE_SERVE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/serve/*.cpp)
add_library(quadface_serve STATIC ${QUADFACE_SERVE_SOURCES})
target_include_directories(quadface_serve PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/serve)
target_link_libraries(quadface_serve PUBLIC quadface_app nlohmann_json::nlohmann_json
    PkgConfig::HTTPLIB)
quadface_warnings(quadface_serve)
set_target_properties(quadface_serve PROPERTIES UNITY_BUILD ${QUADFACE_UNITY_BUILD})

# One file per subcommand in tools/quadface/; each registers itself with the dispatcher.
file(GLOB QUADFACE_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/quadface/*.cpp)
add_executable(quadface ${QUADFACE_CLI_SOURCES})
target_link_libraries(quadface PRIVATE quadface_app quadface_import quadface_serve
    nlohmann_json::nlohmann_json)
# libtinygltf must be loaded before libdraco (which assimp pulls in): draco carries a tinygltf of
# its own with another layout, and the first library in load order wins the symbols at run time;
# with draco's, load_head fails ("FS callback not set") or crashes. Link options come before the
# libraries on the command line, and --no-as-needed keeps the early entry.
find_package(TinyGLTF REQUIRED)
target_link_options(quadface PRIVATE "LINKER:--push-state,--no-as-needed"
    "$<TARGET_LINKER_FILE:TinyGLTF::TinyGLTF>" "LINKER:--pop-state")
set_target_properties(quadface PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_compile_definitions(quadface PRIVATE
    QUADFACE_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/scenes"
    QUADFACE_DEFAULT_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
    QUADFACE_DEFAULT_HEAD_DIR="${PROJECT_BINARY_DIR}/heads/makehuman"
    QUADFACE_DEFAULT_HEADS_DIR="${PROJECT_BINARY_DIR}/heads"
    QUADFACE_SERVE_WEB_DIR="${CMAKE_CURRENT_SOURCE_DIR}/serve/web")
quadface_warnings(quadface)
set_target_properties(quadface PROPERTIES UNITY_BUILD ${QUADFACE_UNITY_BUILD})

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
