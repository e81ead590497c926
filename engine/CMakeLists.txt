# Every module of the engine lives in engine/src/<module>/; sources are picked up by glob so that
# adding a file to a module needs no edit here.
file(GLOB_RECURSE QUADFACE_ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# src/app/ is the application layer above the engine: a library of its own (src/app/CMakeLists.txt).
list(FILTER QUADFACE_ENGINE_SOURCES EXCLUDE REGEX "/src/app/")

add_library(quadface_engine STATIC ${QUADFACE_ENGINE_SOURCES})
include(GpuLayout)
target_include_directories(quadface_engine
    PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include ${QUADFACE_GENERATED_DIR}
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
find_package(TinyGLTF REQUIRED)
find_package(meshoptimizer REQUIRED) # issue 16: levels of detail, vertex cache and fetch order
# Issue 16: PNG and label text without OpenImageIO's start-up (io/png_writer.hpp, text_raster.hpp).
find_package(PNG REQUIRED)
find_package(Freetype REQUIRED)
target_link_libraries(quadface_engine
    PUBLIC glm::glm
    PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads PNG::PNG Freetype::Freetype
        ${CMAKE_DL_LIBS}
        TinyGLTF::TinyGLTF meshoptimizer::meshoptimizer)

# OpenImageIO is a module the engine loads on first use (src/io/oiio_module.hpp): linked, its
# ~240 shared libraries cost every process ~0.35 s of CPU before main(). It lands beside the
# quadface executable; the engine also knows its path in the build tree (the test executables).
add_library(quadface_oiio MODULE ${CMAKE_CURRENT_SOURCE_DIR}/oiio/oiio_module.cpp)
target_include_directories(quadface_oiio PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include
    ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(quadface_oiio PRIVATE OpenImageIO::OpenImageIO)
set_target_properties(quadface_oiio PROPERTIES PREFIX "lib" OUTPUT_NAME quadface_oiio
    LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR} CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
quadface_warnings(quadface_oiio)
add_dependencies(quadface_engine quadface_oiio)
target_compile_definitions(quadface_engine PRIVATE
    QUADFACE_OIIO_MODULE="$<TARGET_FILE:quadface_oiio>")
target_compile_definitions(quadface_engine PRIVATE
    QUADFACE_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/scenes")
quadface_warnings(quadface_engine)
set_target_properties(quadface_engine PROPERTIES UNITY_BUILD ${QUADFACE_UNITY_BUILD})

# Vulkan: loader and build-time shader compiler (shaders/ -> embedded SPIR-V headers).
find_package(Vulkan REQUIRED COMPONENTS glslangValidator)
include(Shaders)
target_link_libraries(quadface_engine PRIVATE Vulkan::Vulkan)
quadface_embed_shaders(quadface_engine
    shaders/deform.comp shaders/normals.comp shaders/mesh.vert shaders/mesh.frag
    shaders/edge_aa.comp) # issue 16: edge antialiasing

# The head-vectorised CPU deformer may fuse multiply-adds (its results are compared with the
# reference within a tolerance); everything else keeps ISO C++'s -ffp-contract=off.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/deform/deform_simd.cpp
    PROPERTIES COMPILE_OPTIONS "-ffp-contract=fast" SKIP_UNITY_BUILD_INCLUSION ON)

# The application layer: the scene, name -> blend, reports, job files, frame patterns, progress,
# sequences and the user jobs, shared by the command line and serve (issue 17).
add_subdirectory(src/app)

# Issue 21: landmarks on photos and renders with dlib (libdlib-dev, libdlib-data). Only
# src/landmark/face_detector.cpp includes dlib; it stays out of the unity build so that its slow
# headers are compiled once, alone.
find_package(dlib REQUIRED)
target_link_libraries(quadface_engine PRIVATE dlib::dlib)
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/landmark/face_detector.cpp
    PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
