find_package(GTest REQUIRED)
include(GoogleTest)

# Unit tests: no device needed. One executable for all of tests/unit/*_test.cpp.
file(GLOB QUADFACE_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*_test.cpp)
add_executable(quadface_unit_tests ${QUADFACE_UNIT_TESTS})
target_link_libraries(quadface_unit_tests PRIVATE quadface_engine quadface_import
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
    target_link_libraries(quadface_cli_tests PRIVATE nlohmann_json::nlohmann_json
        GTest::gtest GTest::gtest_main)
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
    target_link_libraries(quadface_gpu_tests PRIVATE quadface_engine GTest::gtest GTest::gtest_main)
    target_include_directories(quadface_gpu_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
    target_compile_definitions(quadface_gpu_tests PRIVATE
        QUADFACE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
        QUADFACE_MAKEHUMAN_HEAD="${PROJECT_BINARY_DIR}/heads/makehuman")
    add_dependencies(quadface_gpu_tests quadface_default_head)
    quadface_warnings(quadface_gpu_tests)
    gtest_discover_tests(quadface_gpu_tests PROPERTIES LABELS vulkan DISCOVERY_TIMEOUT 60)
endif()
