cmake_minimum_required(VERSION 3.25)
project(snell VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release)
endif()

find_package(embree 3.13 REQUIRED)       # accel/
find_package(glm REQUIRED)               # core/math.h, everywhere
find_package(OpenImageIO REQUIRED)       # src/oiio_module: image formats other than PNG and EXR
find_package(OpenEXR 3 REQUIRED)         # image/exr_file.cpp
find_package(PNG REQUIRED)               # image/png_file.cpp
find_package(TinyGLTF REQUIRED)          # scene/gltf_loader.cpp
find_package(TBB REQUIRED)               # parallel loops: integrators/, raster/, snell bench
find_package(CLI11 REQUIRED)             # src/cli
find_package(nlohmann_json 3 REQUIRED)   # scene files, the JSON validation report, tests
find_package(Threads REQUIRED)           # std::mutex in validate/ and src/cli
find_package(GTest REQUIRED)             # snell_tests
# Only bench/*.cpp would use Google Benchmark, and there are none yet (tools/setup.sh still
# installs libbenchmark-dev for them).
find_package(benchmark QUIET)

set(SNELL_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wconversion-null)

# Every module's sources: src/<module>/*.cpp (the CLI lives apart in src/cli).
file(GLOB_RECURSE SNELL_LIB_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.cpp)
list(FILTER SNELL_LIB_SOURCES EXCLUDE REGEX "/src/(cli|oiio_module)/")

add_library(snell_lib STATIC ${SNELL_LIB_SOURCES})
target_include_directories(snell_lib PUBLIC ${PROJECT_SOURCE_DIR}/include
                                     PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_options(snell_lib PRIVATE ${SNELL_WARNINGS})
# GCC's generic x86-64 tuning clears and copies 32 bytes to 8 kB with `rep stos` / `rep movs`,
# whose start-up costs dozens of cycles: the tracer's small structs (rays, hits, shading
# points) paid it at every ray (perf: 5% of `snell bench`'s pipeline time,
# docs/performance.md). Unrolled moves up to 256 bytes instead; the results are the same.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
    target_compile_options(snell_lib PRIVATE
        -mmemset-strategy=unrolled_loop:256:noalign,libcall:-1:noalign
        -mmemcpy-strategy=unrolled_loop:256:noalign,libcall:-1:noalign)
endif()
target_compile_definitions(snell_lib PUBLIC GLM_ENABLE_EXPERIMENTAL)
# No public header includes nlohmann/json.hpp: JSON is an implementation detail of the library.
target_link_libraries(snell_lib
    PUBLIC glm::glm TBB::tbb Threads::Threads
    PRIVATE embree OpenEXR::OpenEXR PNG::PNG TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json
            ${CMAKE_DL_LIBS})
set_target_properties(snell_lib PROPERTIES OUTPUT_NAME snell)

# OpenImageIO, for every image format but PNG and EXR, is a module that snell loads when it
# first reads such a file (dlopen, src/image/image_file.cpp): Debian's libOpenImageIO links
# ~250 shared libraries, and loading them took 0.3 s of every start (docs/design.md,
# "Start-up"). It is built into the build folder, beside snell and snell_tests, where they
# look for it first.
add_library(snell_oiio MODULE ${PROJECT_SOURCE_DIR}/src/oiio_module/oiio_module.cpp)
target_include_directories(snell_oiio PRIVATE ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/src)
target_compile_options(snell_oiio PRIVATE ${SNELL_WARNINGS})
target_compile_definitions(snell_oiio PRIVATE GLM_ENABLE_EXPERIMENTAL)
target_link_libraries(snell_oiio PRIVATE OpenImageIO::OpenImageIO glm::glm)
set_target_properties(snell_oiio PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
add_dependencies(snell_lib snell_oiio)

file(GLOB SNELL_CLI_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/cli/*.cpp)
add_executable(snell ${SNELL_CLI_SOURCES})
target_include_directories(snell PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_options(snell PRIVATE ${SNELL_WARNINGS})
target_link_libraries(snell PRIVATE snell_lib CLI11::CLI11 nlohmann_json::nlohmann_json)
# `snell figures` reads its scenes from the source tree unless --scenes says otherwise.
target_compile_definitions(snell PRIVATE SNELL_FIGURE_SCENES="${PROJECT_SOURCE_DIR}/scenes/figures")

enable_testing()
file(GLOB SNELL_TEST_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/*_test.cpp)
add_executable(snell_tests ${SNELL_TEST_SOURCES})
target_include_directories(snell_tests PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)
target_compile_options(snell_tests PRIVATE ${SNELL_WARNINGS})
target_compile_definitions(snell_tests PRIVATE
    SNELL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SNELL_BINARY="$<TARGET_FILE:snell>"
    SNELL_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
target_link_libraries(snell_tests
    PRIVATE snell_lib nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main
            OpenImageIO::OpenImageIO)  # tests/texture_load_test.cpp writes its files with it
add_dependencies(snell_tests snell)

# One ctest entry per GoogleTest case, each with exactly one of these labels (README,
# "Building by hand"):
#   unit      fast checks of one module against closed forms or exact expectations (the default:
#             every test not listed below)
#   stat      statistical verdicts on random samples: chi-square goodness of fit, Monte Carlo
#             estimates against their standard error or noise level, convergence rates
#   validate  the refraction validation sweep and the thick-plate closed forms and tracers it is
#             checked with (tests/refraction_validation_test.cpp, tests/plate_test.cpp)
#   cli       runs the snell binary
#   slurm     submits to a running Slurm (only `ctest --preset slurm`, tools/slurm_test.sh)
# and `slow` as well when it takes more than 5 s under `ctest --preset release`.
# Patterns are --gtest_filter patterns on GoogleTest names. Each gtest_discover_tests call
# discovers one label's tests, so the patterns of stat, validate and cli must not overlap.
set(SNELL_STAT_TESTS
    ChiSquareHarness.*
    Distribution2DStat.*
    CosineHemisphere.*
    DiffuseTransmission.ChiSquareMatchesPdf
    DiffuseTransmission.SamplesMatchEvalAndFurnaceIsExact
    RoughDielectric/RoughDielectricSampler.*
    RoughDielectric.FurnaceNeverCreatesEnergy
    RoughDielectric.SmallAlphaMatchesSmoothDielectric
    Film.ErrorEstimateOfKnownNoise
    Progressive.ErrorFallsAsOneOverSqrtSppAndEstimateMatchesTruth
    PathTracer.RoughnessToZeroConvergesToSmoothGlass
    PathTracer.SmoothGlassAgreesWithWhitted)
set(SNELL_VALIDATE_TESTS RefractionValidation.* Plate*)
# `slurm`: submits to a running Slurm (tests/slurm_farm_test.cpp); not in the release or
# debug-asan test presets, run by tools/slurm_test.sh (`ctest --preset slurm`) after it has
# started a single-node cluster.
set(SNELL_SLURM_TESTS SlurmFarm.*)
set(SNELL_CLI_TESTS
    CliTest.* MergeCli.* CropCli.* ProgressiveCli.* FiguresCli.* GltfLoader.CliRendersAGltfFileAndPrintsWarnings
    ImageFile.SnellLoadsOpenImageIoOnlyForTheFormatsThatNeedIt
    GltfScene.ListCamerasAndChooseOneOnTheCommandLine
    Signals/InterruptCli.* FaultCli.* HonestOutputCli.* FarmCli.*)
# ctest names of the tests that also get `slow`.
set(SNELL_SLOW_TESTS
    MergeCli.OverlappingMissingAndForeignRangesAreRejected
    MergeCli.TruncatedCorruptAndMismatchedPartsAreRefusedByName
    Progressive.ErrorFallsAsOneOverSqrtSppAndEstimateMatchesTruth
    FiguresCli.QuickWritesEveryAvailableFigureAndTheIndex)

include(GoogleTest)
list(JOIN SNELL_STAT_TESTS ":" stat_filter)
list(JOIN SNELL_VALIDATE_TESTS ":" validate_filter)
list(JOIN SNELL_CLI_TESTS ":" cli_filter)
list(JOIN SNELL_SLURM_TESTS ":" slurm_filter)
# Unit: everything else. NO_PRETTY_VALUES: for a parameterised suite with named instances
# (Lights/RasterShadow .../spot) CMake 3.25 would otherwise keep GoogleTest's
# "# GetParam() = <bytes>" comment, with pointer values, in the ctest name.
gtest_discover_tests(snell_tests DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES
    TEST_FILTER "*-${stat_filter}:${validate_filter}:${cli_filter}:${slurm_filter}"
    TEST_LIST snell_tests_unit PROPERTIES LABELS unit)
foreach(label IN ITEMS stat validate cli slurm)
    gtest_discover_tests(snell_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "${${label}_filter}"
        TEST_LIST snell_tests_${label} PROPERTIES LABELS ${label})
endforeach()
# gtest_discover_tests cannot pass a list-valued LABELS through PROPERTIES in CMake 3.25, so
# `slow` is added by a script that ctest runs after the discovered tests are defined; it also
# warns when a slow name is unknown or a test was discovered by two calls.
file(CONFIGURE OUTPUT "${PROJECT_BINARY_DIR}/snell_tests_slow_labels.cmake" CONTENT [=[
set(slow "@SNELL_SLOW_TESTS@")
foreach(label IN ITEMS unit stat validate cli slurm)
    foreach(name IN LISTS snell_tests_${label})
        list(FIND slow "${name}" index)
        if(NOT index EQUAL -1)
            set_tests_properties("${name}" PROPERTIES LABELS "${label};slow")
            list(REMOVE_ITEM slow "${name}")
        endif()
    endforeach()
endforeach()
if(slow)
    message(WARNING "SNELL_SLOW_TESTS names tests that do not exist: ${slow}")
endif()
set(all ${snell_tests_unit} ${snell_tests_stat} ${snell_tests_validate} ${snell_tests_cli}
    ${snell_tests_slurm})
list(LENGTH all discovered)
list(REMOVE_DUPLICATES all)
list(LENGTH all distinct)
if(NOT discovered EQUAL distinct)
    message(WARNING "the stat, validate and cli patterns overlap: some tests are defined twice")
endif()
]=] @ONLY)
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES
    "${PROJECT_BINARY_DIR}/snell_tests_slow_labels.cmake")

# Benchmarks: only when there are sources in bench/ and Google Benchmark is installed.
file(GLOB SNELL_BENCH_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/bench/*.cpp)
if(SNELL_BENCH_SOURCES AND NOT benchmark_FOUND)
    message(STATUS "bench/ has sources but Google Benchmark is missing: snell_bench is not built "
                   "(install libbenchmark-dev)")
elseif(SNELL_BENCH_SOURCES)
    add_executable(snell_bench ${SNELL_BENCH_SOURCES})
    target_compile_options(snell_bench PRIVATE ${SNELL_WARNINGS})
    target_link_libraries(snell_bench PRIVATE snell_lib benchmark::benchmark benchmark::benchmark_main)
endif()

# libFuzzer targets in tests/fuzz: only with clang, in the `fuzz` preset (docs/fuzzing.md).
option(SNELL_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only)" OFF)
if(SNELL_FUZZ)
    add_subdirectory(tests/fuzz)
endif()
