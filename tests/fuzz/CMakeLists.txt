# libFuzzer targets (docs/fuzzing.md). Configured only by the `fuzz` preset, which builds
# the whole project with clang, -fsanitize=address,undefined and the coverage
# instrumentation of -fsanitize=fuzzer-no-link; each target links libFuzzer's main.
foreach(target fuzz_scene fuzz_gltf fuzz_film)
    add_executable(${target} ${target}.cpp)
    target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/src)
    target_compile_options(${target} PRIVATE ${SNELL_WARNINGS} -fsanitize=fuzzer)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(${target} PRIVATE snell_lib)
    set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
endforeach()
