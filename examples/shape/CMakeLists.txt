# hnuss_folds: fold counts of the limit surface on a generated corpus (docs/shape.md), built as
# ./build/hnuss_folds. The corpus and the fold measures are headers that tests/test_folds.cpp
# uses too. Catmull–Clark, the reference on meshes with uniform intervals, needs OpenSubdiv.
add_executable(hnuss_folds hnuss_folds.cpp catmark_samples.cpp catmark_samples.h fold_measure.h shape_corpus.h)
target_link_libraries(hnuss_folds PRIVATE hnuss::far)
if(TARGET OpenSubdiv::osdCPU)
    target_link_libraries(hnuss_folds PRIVATE OpenSubdiv::osdCPU)
    target_compile_definitions(hnuss_folds PRIVATE HNUSS_HAVE_OPENSUBDIV=1)
endif()
hnuss_target_warnings(hnuss_folds)
set_target_properties(hnuss_folds PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")
