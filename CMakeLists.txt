cmake_minimum_required(VERSION 3.25)
project(snell VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release)
endif()

find_package(embree 3.13 REQUIRED)
find_package(glm REQUIRED)
find_package(OpenImageIO REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(TBB REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)

set(SNELL_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wconversion-null)

# Every module's sources: src/<module>/*.cpp (the CLI lives apart in src/cli).
file(GLOB_RECURSE SNELL_LIB_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.cpp)
list(FILTER SNELL_LIB_SOURCES EXCLUDE REGEX "/src/cli/")

add_library(snell_lib STATIC ${SNELL_LIB_SOURCES})
target_include_directories(snell_lib PUBLIC ${PROJECT_SOURCE_DIR}/include
                                     PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_options(snell_lib PRIVATE ${SNELL_WARNINGS})
target_compile_definitions(snell_lib PUBLIC GLM_ENABLE_EXPERIMENTAL
                                            SNELL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(snell_lib
    PUBLIC glm::glm nlohmann_json::nlohmann_json TBB::tbb Threads::Threads
    PRIVATE embree OpenImageIO::OpenImageIO TinyGLTF::TinyGLTF)
set_target_properties(snell_lib PROPERTIES OUTPUT_NAME snell)

file(GLOB SNELL_CLI_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/cli/*.cpp)
add_executable(snell ${SNELL_CLI_SOURCES})
target_include_directories(snell PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_options(snell PRIVATE ${SNELL_WARNINGS})
target_link_libraries(snell PRIVATE snell_lib CLI11::CLI11)

enable_testing()
file(GLOB SNELL_TEST_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/*_test.cpp)
add_executable(snell_tests ${SNELL_TEST_SOURCES})
target_include_directories(snell_tests PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)
target_compile_options(snell_tests PRIVATE ${SNELL_WARNINGS})
target_compile_definitions(snell_tests PRIVATE
    SNELL_BINARY="$<TARGET_FILE:snell>"
    SNELL_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
target_link_libraries(snell_tests PRIVATE snell_lib GTest::gtest GTest::gtest_main)
add_dependencies(snell_tests snell)

# One ctest entry per GoogleTest case.
include(GoogleTest)
gtest_discover_tests(snell_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

file(GLOB SNELL_BENCH_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/bench/*.cpp)
if(SNELL_BENCH_SOURCES)
    add_executable(snell_bench ${SNELL_BENCH_SOURCES})
    target_compile_options(snell_bench PRIVATE ${SNELL_WARNINGS})
    target_link_libraries(snell_bench PRIVATE snell_lib benchmark::benchmark benchmark::benchmark_main)
endif()

# libFuzzer targets in tests/fuzz: only with clang, in the `fuzz` preset (docs/fuzzing.md).
option(SNELL_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only)" OFF)
if(SNELL_FUZZ)
    add_subdirectory(tests/fuzz)
endif()
