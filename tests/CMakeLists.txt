find_package(GTest REQUIRED)
include(GoogleTest)

# Unit tests: no device needed. One executable for all of tests/unit/*_test.cpp.
file(GLOB QUADFACE_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*_test.cpp)
add_executable(quadface_unit_tests ${QUADFACE_UNIT_TESTS})
target_link_libraries(quadface_unit_tests PRIVATE quadface_app quadface_import
    nlohmann_json::nlohmann_json
    Eigen3::Eigen GTest::gtest GTest::gtest_main)
target_include_directories(quadface_unit_tests PRIVATE ${PROJECT_SOURCE_DIR}/engine/src
    ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(quadface_unit_tests PRIVATE
    QUADFACE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
quadface_warnings(quadface_unit_tests)
gtest_discover_tests(quadface_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# CLI tests: run the quadface binary as a user would (tests/cli/*_test.cpp).
file(GLOB QUADFACE_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*_test.cpp)
if(QUADFACE_CLI_TESTS)
    add_executable(quadface_cli_tests ${QUADFACE_CLI_TESTS})
    # zlib: the interruption test inflates the frames left behind to prove them complete.
    find_package(ZLIB REQUIRED)
    # The engine: a test reads the images the binary wrote and projects feature points with the
    # renderer's camera to check where the head was drawn.
    target_link_libraries(quadface_cli_tests PRIVATE quadface_engine nlohmann_json::nlohmann_json
        GTest::gtest GTest::gtest_main ZLIB::ZLIB)
    target_include_directories(quadface_cli_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_definitions(quadface_cli_tests PRIVATE
        QUADFACE_BINARY="$<TARGET_FILE:quadface>"
        QUADFACE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
        QUADFACE_MAKEHUMAN_HEAD="${PROJECT_BINARY_DIR}/heads/makehuman")
    add_dependencies(quadface_cli_tests quadface quadface_default_head)
    quadface_warnings(quadface_cli_tests)
    gtest_discover_tests(quadface_cli_tests PROPERTIES LABELS cli DISCOVERY_TIMEOUT 60)
endif()

# GPU tests: need a Vulkan device (lavapipe in CI). A missing device fails them unless
# QUADFACE_ALLOW_NO_DEVICE=1. Validation layers are on and every test asserts zero messages.
file(GLOB QUADFACE_GPU_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gpu/*_test.cpp)
if(QUADFACE_GPU_TESTS)
    add_executable(quadface_gpu_tests ${QUADFACE_GPU_TESTS})
    target_link_libraries(quadface_gpu_tests PRIVATE quadface_app GTest::gtest GTest::gtest_main)
    # engine/src: the wrinkle test reads the sites and fans the renderer builds (issue 15).
    target_include_directories(quadface_gpu_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests
        ${PROJECT_SOURCE_DIR}/engine/src)
    target_compile_definitions(quadface_gpu_tests PRIVATE
        QUADFACE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
        QUADFACE_MAKEHUMAN_HEAD="${PROJECT_BINARY_DIR}/heads/makehuman")
    add_dependencies(quadface_gpu_tests quadface_default_head)
    quadface_warnings(quadface_gpu_tests)
    gtest_discover_tests(quadface_gpu_tests PROPERTIES LABELS vulkan DISCOVERY_TIMEOUT 60)
endif()

# quadface serve (issue 8): the HTTP API against a server on 127.0.0.1 (an ephemeral port), with
# the MakeHuman head of the build tree and a Vulkan device (lavapipe in CI).
file(GLOB QUADFACE_SERVE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/serve/*_test.cpp)
if(QUADFACE_SERVE_TESTS)
    add_executable(quadface_serve_tests ${QUADFACE_SERVE_TESTS})
    target_link_libraries(quadface_serve_tests PRIVATE quadface_serve GTest::gtest
        GTest::gtest_main)
    target_compile_definitions(quadface_serve_tests PRIVATE
        QUADFACE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
        QUADFACE_BINARY="$<TARGET_FILE:quadface>"
        QUADFACE_MAKEHUMAN_HEAD_DIR="${PROJECT_BINARY_DIR}/heads/makehuman")
    # The agreement test runs the quadface binary beside the in-process ServeApp.
    add_dependencies(quadface_serve_tests quadface quadface_default_head)
    quadface_warnings(quadface_serve_tests)
    gtest_discover_tests(quadface_serve_tests PROPERTIES LABELS "vulkan;serve"
        DISCOVERY_TIMEOUT 60)
endif()

# The page in headless Chromium (Debian's chromium driven by playwright-core from npm, installed
# by the script into the build tree from tests/e2e/package-lock.json).
add_test(NAME serve_e2e_chromium
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/run.sh $<TARGET_FILE:quadface>
        ${PROJECT_BINARY_DIR}/e2e)
set_tests_properties(serve_e2e_chromium PROPERTIES LABELS "e2e;vulkan" TIMEOUT 300
    RUN_SERIAL TRUE)

# Every head asset the importers write is valid glTF (issue 13): the Khronos glTF Validator from
# npm (tests/gltf/package-lock.json, installed by the script into the build tree) over the
# MakeHuman head of the build and an ICT head the script imports from ../shared/heads.
add_test(NAME head_assets_gltf_valid
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/gltf/run.sh $<TARGET_FILE:quadface>
        ${PROJECT_BINARY_DIR}/gltf ${PROJECT_BINARY_DIR}/heads/makehuman
        ${PROJECT_SOURCE_DIR}/../shared/heads/ict-facekit-light.tar.xz)
set_tests_properties(head_assets_gltf_valid PROPERTIES LABELS "gltf;import" TIMEOUT 600)

# The legibility instrument on two images (tools/legibility: @vladmandic/human's emotion model,
# npm packages installed by the script into the build tree from tools/legibility/package-lock.json).
add_test(NAME legibility_smoke
    COMMAND bash ${PROJECT_SOURCE_DIR}/tools/legibility/smoke.sh $<TARGET_FILE:quadface>
        ${PROJECT_BINARY_DIR}/heads/makehuman ${PROJECT_BINARY_DIR}/legibility)
set_tests_properties(legibility_smoke PROPERTIES LABELS "e2e;vulkan" TIMEOUT 300)

# quadface slurm on a real one-node Slurm cluster (issue 20): tools/slurm-local.sh starts munged,
# slurmctld and slurmd with their state in this build tree (ports and node name from its path, so
# two builds' runs never meet); the script stops them however it ends. Missing Slurm fails it.
add_test(NAME slurm_local_cluster
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/run.sh $<TARGET_FILE:quadface>
        ${PROJECT_BINARY_DIR}/slurm-test ${PROJECT_SOURCE_DIR})
# COST (seconds under the sanitizer build, session 11: 51): a fresh clone has no CTest cost data
# and would start the suite's long poles last, leaving one core idle at the end of the run.
set_tests_properties(slurm_local_cluster PROPERTIES LABELS "slurm;vulkan" TIMEOUT 600 COST 60)

# Issue 21: landmarks (dlib) on the heads' renders and on photos made from them. One ctest entry
# runs the whole executable, so the 68-point shape predictor loads once.
file(GLOB QUADFACE_LANDMARK_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/landmarks/*_test.cpp)
add_executable(quadface_landmark_tests ${QUADFACE_LANDMARK_TESTS})
target_link_libraries(quadface_landmark_tests PRIVATE quadface_app quadface_import
    GTest::gtest GTest::gtest_main)
target_include_directories(quadface_landmark_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests
    ${PROJECT_SOURCE_DIR}/tools/import)
target_compile_definitions(quadface_landmark_tests PRIVATE
    QUADFACE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
quadface_warnings(quadface_landmark_tests)
add_test(NAME landmarks_auto_fdp_and_photos COMMAND quadface_landmark_tests)
# 14 s in the normal build, 136 s under ASan (session 11): the longest test, so it starts first
# (COST, as slurm_local_cluster's) and its timeout leaves room for a slower CI machine.
set_tests_properties(landmarks_auto_fdp_and_photos PROPERTIES LABELS "vulkan;landmarks"
    TIMEOUT 600 COST 140)
