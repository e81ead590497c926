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
# The engine and the tools compile as unity (jumbo) translation units: each batch instantiates the
# JSON, GLM and Eigen templates once instead of once per file (the sanitizer build, which CI makes
# besides the normal one, took 269 s instead of 371 s on 2 cores). File-local names must therefore be unique within a target; the tests
# keep one translation unit per file.
option(QUADFACE_UNITY_BUILD "Compile the engine and the tools as unity translation units" ON)
set(CMAKE_UNITY_BUILD_BATCH_SIZE 8)
option(QUADFACE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(QUADFACE_SANITIZE)
    add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
    add_link_options(-fsanitize=address,undefined)
endif()
# libFuzzer targets of every parser (tests/fuzz/). Clang only, in a build directory of its own:
#   cmake -S . -B build-fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DQUADFACE_FUZZ=ON
# Everything is instrumented for coverage and built with ASan + UBSan. The test suites are built
# too unless -DQUADFACE_BUILD_TESTS=OFF, so CI's sanitizer build (tools/run-tests.sh) is this one
# build: the sanitized unit and CLI tests and the fuzz targets share one instrumented engine.
option(QUADFACE_FUZZ "Build the libFuzzer targets in tests/fuzz (clang)" OFF)
if(QUADFACE_FUZZ)
    if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
        message(FATAL_ERROR "QUADFACE_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++)")
    endif()
    add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
        -fno-sanitize-recover=all)
    add_link_options(-fsanitize=address,undefined)
endif()

find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(glm REQUIRED)
find_package(OpenImageIO REQUIRED)
# Debian's OpenImageIO config lists /usr/include/opencv4 as an include directory although the
# OpenImageIO headers we use need no OpenCV; drop it so libopencv-dev is not a build dependency.
foreach(_oiio_target OpenImageIO::OpenImageIO OpenImageIO::OpenImageIO_Util)
    get_target_property(_oiio_dirs ${_oiio_target} INTERFACE_INCLUDE_DIRECTORIES)
    if(_oiio_dirs)
        list(FILTER _oiio_dirs EXCLUDE REGEX "opencv")
        set_target_properties(${_oiio_target} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES
            "${_oiio_dirs}")
    endif()
endforeach()

# Where the project reads its data (scenes/) and the shared folder beside the checkout.
set(QUADFACE_SOURCE_DIR ${PROJECT_SOURCE_DIR})

add_subdirectory(engine)
add_subdirectory(tools)
if(QUADFACE_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
endif()
# The CPU kernels' Google Benchmark (bench/); not in the instrumented fuzz build.
if(NOT QUADFACE_FUZZ)
    add_subdirectory(bench)
endif()
if(QUADFACE_FUZZ)
    add_subdirectory(tests/fuzz)
endif()
