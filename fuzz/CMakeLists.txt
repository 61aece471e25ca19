# libFuzzer targets (-DHNUSS_FUZZ=ON with clang; the top-level CMakeLists instruments the
# libraries): fuzz_obj_reader (the OBJ + tag reader) and fuzz_pipeline (read, validate, refine,
# tables, evaluation, limit stencils). Their bodies live in fuzz_targets.cpp, which
# tests/test_fuzz_regressions.cpp also runs on the inputs kept in tests/fuzz_regressions/.
foreach(_name fuzz_obj_reader fuzz_pipeline)
    add_executable(${_name} ${_name}.cpp fuzz_targets.cpp)
    target_link_libraries(${_name} PRIVATE hnuss::osd hnuss::far)
    target_link_options(${_name} PRIVATE -fsanitize=fuzzer)
    hnuss_target_warnings(${_name})
endforeach()
