# The Python package hnuss: python/hnuss (the API, numpy and scipy.sparse) and its extension
# module hnuss._hnuss (nanobind, python/src), assembled in the build tree as build/python/hnuss so
# that the tests import it from there; `pip install .` (pyproject.toml, scikit-build-core) installs
# the same files. HNUSS_PYTHON_EXECUTABLE: cmake/HnussPython.cmake.
set(Python_EXECUTABLE "${HNUSS_PYTHON_EXECUTABLE}")
find_package(Python 3.8 COMPONENTS Interpreter Development.Module REQUIRED)
execute_process(COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir
                OUTPUT_STRIP_TRAILING_WHITESPACE OUTPUT_VARIABLE nanobind_ROOT COMMAND_ERROR_IS_FATAL ANY)
find_package(nanobind CONFIG REQUIRED)

# far is linked statically into the module: position-independent code (no result changes).
set_target_properties(hnuss_far hnuss_osd PROPERTIES POSITION_INDEPENDENT_CODE ON)
nanobind_add_module(_hnuss NB_STATIC
    src/module.cpp src/mesh_bindings.cpp src/refiner_bindings.cpp src/limit_bindings.cpp src/evaluator_bindings.cpp
    src/face_varying_bindings.cpp)
target_link_libraries(_hnuss PRIVATE hnuss_far hnuss_osd)
target_include_directories(_hnuss PRIVATE "${PROJECT_SOURCE_DIR}")

set(_package "${CMAKE_BINARY_DIR}/python/hnuss")
set_target_properties(_hnuss PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${_package}")
configure_file(hnuss/__init__.py "${_package}/__init__.py" COPYONLY)
configure_file(hnuss/py.typed "${_package}/py.typed" COPYONLY)
# Type stubs of the extension module (the package's own API is annotated Python). Imported as a
# top-level module from its own folder, so that the package (which imports numpy and scipy) is
# not: pip's isolated build environment has neither.
nanobind_add_stub(_hnuss_stub MODULE _hnuss OUTPUT "${_package}/_hnuss.pyi"
                  PYTHON_PATH "${_package}" DEPENDS _hnuss)

if(SKBUILD)
    install(TARGETS _hnuss LIBRARY DESTINATION hnuss COMPONENT python)
    install(FILES hnuss/__init__.py hnuss/py.typed "${_package}/_hnuss.pyi" DESTINATION hnuss COMPONENT python)
endif()

if(HNUSS_BUILD_TESTS AND TARGET hnuss)
    # pytest, run by ctest like every other suite; the CLI for the equality-with-outputs tests.
    add_test(NAME Python.pytest
             COMMAND "${Python_EXECUTABLE}" -m pytest -q -p no:cacheprovider "${CMAKE_CURRENT_SOURCE_DIR}/tests")
    set_tests_properties(Python.pytest PROPERTIES ENVIRONMENT
        "PYTHONPATH=${CMAKE_BINARY_DIR}/python;HNUSS_CLI=$<TARGET_FILE:hnuss>;HNUSS_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()
