# The Python package `asvp`: a pybind11 module over the C++ libraries plus pure-Python parts
# (the highway-env adapter). Built into <build>/python/asvp, so that
#   PYTHONPATH=<build>/python /usr/bin/python3 -c "import asvp"
# works from the build tree. Only Debian's interpreter is used (never a pyenv / venv one).

set(ASVP_PYTHON_EXECUTABLE "/usr/bin/python3" CACHE FILEPATH
  "The Python interpreter the module is built for and tested with")
if(NOT DEFINED Python3_EXECUTABLE)
  set(Python3_EXECUTABLE "${ASVP_PYTHON_EXECUTABLE}")
endif()
find_package(Python3 3.8 REQUIRED COMPONENTS Interpreter Development NumPy)
# With Python3 found first, pybind11 uses FindPython's targets for the same interpreter.
find_package(pybind11 2.6 CONFIG REQUIRED)

set(ASVP_PY_PACKAGE_DIR ${CMAKE_CURRENT_BINARY_DIR}/asvp)

# ---------------------------------------------------------------- docstrings from the headers
file(GLOB_RECURSE ASVP_PY_DOC_HEADERS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/include/asvp/*.hpp)
set(ASVP_PY_DOC_OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/asvp_docstrings.hpp)
add_custom_command(
  OUTPUT ${ASVP_PY_DOC_OUTPUT}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/generated
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/gen_docstrings.py
          ${ASVP_PY_DOC_OUTPUT} ${ASVP_PY_DOC_HEADERS}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tools/gen_docstrings.py ${ASVP_PY_DOC_HEADERS}
  COMMENT "Generating the Python docstrings from the C++ header comments"
  VERBATIM)

# ---------------------------------------------------------------- the extension module
set(ASVP_PY_SOURCES src/module.cpp src/common.cpp src/core.cpp src/results.cpp src/data.cpp src/sim.cpp
  src/eval.cpp)
pybind11_add_module(asvp_python MODULE NO_EXTRAS ${ASVP_PY_SOURCES} ${ASVP_PY_DOC_OUTPUT})
set_target_properties(asvp_python PROPERTIES
  OUTPUT_NAME _asvp
  LIBRARY_OUTPUT_DIRECTORY ${ASVP_PY_PACKAGE_DIR}
  CXX_VISIBILITY_PRESET hidden)
target_include_directories(asvp_python PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_compile_definitions(asvp_python PRIVATE ASVP_PY_VERSION="${PROJECT_VERSION}")
target_link_libraries(asvp_python PRIVATE asvp::asvp asvp_warnings)
foreach(layer data sim eval)
  if(TARGET asvp_${layer})
    string(TOUPPER ${layer} LAYER)
    target_link_libraries(asvp_python PRIVATE asvp_${layer})
    target_compile_definitions(asvp_python PRIVATE ASVP_PY_WITH_${LAYER})
  endif()
endforeach()

# ---------------------------------------------------------------- pure-Python files
file(GLOB ASVP_PY_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/asvp/*.py)
set(ASVP_PY_COPIES)
foreach(file ${ASVP_PY_FILES})
  get_filename_component(name ${file} NAME)
  add_custom_command(
    OUTPUT ${ASVP_PY_PACKAGE_DIR}/${name}
    COMMAND ${CMAKE_COMMAND} -E copy ${file} ${ASVP_PY_PACKAGE_DIR}/${name}
    DEPENDS ${file}
    VERBATIM)
  list(APPEND ASVP_PY_COPIES ${ASVP_PY_PACKAGE_DIR}/${name})
endforeach()
add_custom_target(asvp_python_files ALL DEPENDS ${ASVP_PY_COPIES})
add_dependencies(asvp_python asvp_python_files)

# ---------------------------------------------------------------- reference for the tests
# Plans a snapshot with the C++ library alone and prints the samples with %.17g.
if(TARGET asvp_data)
  add_executable(asvp_py_reference tools/reference.cpp)
  target_link_libraries(asvp_py_reference PRIVATE asvp_data asvp_warnings)
  set_target_properties(asvp_py_reference PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endif()

# ---------------------------------------------------------------- tests (pytest under CTest)
if(ASVP_BUILD_TESTS)
  set(ASVP_PY_TEST_ENV
    "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}"
    "PYTHONDONTWRITEBYTECODE=1"
    "PYTHONNOUSERSITE=1"
    "ASVP_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    "ASVP_PYTHON=${Python3_EXECUTABLE}")
  if(TARGET asvp_py_reference)
    list(APPEND ASVP_PY_TEST_ENV "ASVP_PY_REFERENCE=$<TARGET_FILE:asvp_py_reference>")
  endif()
  if(TARGET asvp_cli)
    list(APPEND ASVP_PY_TEST_ENV "ASVP_CLI=$<TARGET_FILE:asvp_cli>")
  endif()
  # One CTest test per test file; pytest's exit status is the test's result (a failing or
  # missing test fails it: exit 5 "no tests collected" counts as a failure too).
  file(GLOB ASVP_PY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  foreach(test ${ASVP_PY_TESTS})
    get_filename_component(stem ${test} NAME_WE)
    add_test(NAME python.${stem}
      COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider -rs ${test}
      WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(python.${stem} PROPERTIES ENVIRONMENT "${ASVP_PY_TEST_ENV}" TIMEOUT 900
      LABELS python)
  endforeach()
endif()
