# The Python module `slung` (README "Python"): the compiled part slung/_slung*.so (pybind11) next
# to the pure-Python package files, in build/python/slung, so that
#   PYTHONPATH=build/python python3 -c "import slung"
# works in the build tree. Debian's interpreter (/usr/bin/python3, which has python3-numpy) is
# preferred over a version manager's python3 on PATH.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
find_package(pybind11 2.10 CONFIG REQUIRED)
# The interpreter, for tests/install_test.sh.
set(SLUNG_PYTHON_EXE ${Python3_EXECUTABLE} CACHE INTERNAL "")

set(SLUNG_PY_BUILD_DIR ${CMAKE_BINARY_DIR}/python/slung)
pybind11_add_module(_slung MODULE NO_EXTRAS src/module.cpp src/py_controller.cpp src/envs.cpp)
target_link_libraries(_slung PRIVATE slung::io Python3::NumPy slung_warnings)
set_target_properties(_slung PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${SLUNG_PY_BUILD_DIR})
add_dependencies(_slung slung_scenarios slung_viewer)

# The pure-Python files, copied next to the extension.
file(GLOB_RECURSE SLUNG_PY_FILES CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/slung
     ${CMAKE_CURRENT_SOURCE_DIR}/slung/*.py)
set(SLUNG_PY_COPIES)
foreach(f IN LISTS SLUNG_PY_FILES)
  add_custom_command(OUTPUT ${SLUNG_PY_BUILD_DIR}/${f}
                     COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/slung/${f}
                             ${SLUNG_PY_BUILD_DIR}/${f}
                     DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/slung/${f} VERBATIM)
  list(APPEND SLUNG_PY_COPIES ${SLUNG_PY_BUILD_DIR}/${f})
endforeach()
add_custom_target(slung_python_files ALL DEPENDS ${SLUNG_PY_COPIES})
add_dependencies(_slung slung_python_files)

# Installed where Debian's python3 looks: P/lib/python3/dist-packages for P = /usr, else
# P/lib/python3.X/dist-packages (/usr/local/lib/python3.11/dist-packages by default).
if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(SLUNG_PYTHON_DEFAULT_DIR lib/python3/dist-packages)
else()
  set(SLUNG_PYTHON_DEFAULT_DIR
      lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages)
endif()
set(SLUNG_PYTHON_INSTALL_DIR ${SLUNG_PYTHON_DEFAULT_DIR} CACHE STRING
    "Where `cmake --install` puts the Python package slung (relative to the prefix)")
install(TARGETS _slung LIBRARY DESTINATION ${SLUNG_PYTHON_INSTALL_DIR}/slung)
install(DIRECTORY slung/ DESTINATION ${SLUNG_PYTHON_INSTALL_DIR}/slung FILES_MATCHING
        PATTERN "*.py" PATTERN "__pycache__" EXCLUDE)

# The Python tests (pytest from Debian's python3-pytest), run by ctest and so by .ci/run.
if(SLUNG_BUILD_TESTS)
  foreach(t IN ITEMS api envs sweep spaces checker bad_input)
    add_test(NAME python_${t}
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                     ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_${t}.py
             WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/tests)
    set_tests_properties(python_${t} PROPERTIES ENVIRONMENT
                         "PYTHONPATH=${CMAKE_BINARY_DIR}/python;SLUNG_CLI=$<TARGET_FILE:slung>;PYTHONDONTWRITEBYTECODE=1")
  endforeach()
endif()
