cmake_minimum_required(VERSION 3.25)
project(quadface VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
    set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(Warnings)

option(QUADFACE_BUILD_TESTS "Build the test suite" ON)
option(QUADFACE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(QUADFACE_SANITIZE)
    add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
    add_link_options(-fsanitize=address,undefined)
endif()

find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(glm REQUIRED)

# Where the project reads its data (scenes/) and the shared folder beside the checkout.
set(QUADFACE_SOURCE_DIR ${PROJECT_SOURCE_DIR})

add_subdirectory(engine)
add_subdirectory(tools)
if(QUADFACE_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
endif()
