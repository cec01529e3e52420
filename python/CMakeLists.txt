# The Python module magadcs (docs/python.md): the compiled extension magadcs._core (pybind11) and
# the pure-Python package around it, importable from ${PROJECT_BINARY_DIR}/python and installed
# into MAGADCS_PYTHON_INSTALL_DIR.
# Under the sanitizers an extension module needs their runtime preloaded into the interpreter
# (LD_PRELOAD=libasan.so): tools/test.sh's ASan phase builds without the module.
if(MAGADCS_SANITIZE OR MAGADCS_FUZZ)
  message(STATUS "MAGADCS_PYTHON: not built with MAGADCS_SANITIZE or MAGADCS_FUZZ")
  set(MAGADCS_PYTHON OFF CACHE BOOL "Build the Python module" FORCE)
  return()
endif()
if(NOT DEFINED Python_EXECUTABLE)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python 3.9 COMPONENTS Interpreter Development.Module)
if(Python_FOUND)
  find_package(pybind11 CONFIG)
endif()
if(NOT Python_FOUND OR NOT pybind11_FOUND)
  message(STATUS "MAGADCS_PYTHON: Python >= 3.9 with its development headers or pybind11 not found; "
                 "the Python module is not built (Debian: python3-dev pybind11-dev, then -DMAGADCS_PYTHON=ON)")
  set(MAGADCS_PYTHON OFF CACHE BOOL "Build the Python module" FORCE)
  return()
endif()

# the static library goes into a shared object
set_target_properties(magadcs PROPERTIES POSITION_INDEPENDENT_CODE ON)
# (in this build tree the command line and the tests link the same position-independent library)

include(GNUInstallDirs)
# Debian's layouts: /usr/lib/python3/dist-packages for the system prefix and
# /usr/local/lib/python3.X/dist-packages for /usr/local, both on its interpreter's sys.path.
# Not ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages: with the prefix /usr, GNUInstallDirs makes
# LIBDIR the multiarch lib/x86_64-linux-gnu, which no Python searches.
if(DEFINED SKBUILD_PLATLIB_DIR)
  set(magadcs_python_default_dir "${SKBUILD_PLATLIB_DIR}")
elseif(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(magadcs_python_default_dir "lib/python3/dist-packages")
else()
  set(magadcs_python_default_dir "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages")
endif()
set(MAGADCS_PYTHON_INSTALL_DIR "${magadcs_python_default_dir}" CACHE PATH
    "Where the package magadcs is installed (relative to the prefix unless absolute)")

# The package in the build tree: PYTHONPATH=${PROJECT_BINARY_DIR}/python finds it.
set(magadcs_python_pkg ${PROJECT_BINARY_DIR}/python/magadcs)
pybind11_add_module(magadcs_core_py MODULE
  src/module.cpp src/bind_field.cpp src/bind_orbit.cpp src/bind_scenario.cpp)
set_target_properties(magadcs_core_py PROPERTIES OUTPUT_NAME _core LIBRARY_OUTPUT_DIRECTORY ${magadcs_python_pkg})
target_link_libraries(magadcs_core_py PRIVATE magadcs nlohmann_json::nlohmann_json)
target_include_directories(magadcs_core_py PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)

# The pure-Python files, copied next to the extension whenever they change.
file(GLOB magadcs_python_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/magadcs/*.py
     ${CMAKE_CURRENT_SOURCE_DIR}/magadcs/*.pyi ${CMAKE_CURRENT_SOURCE_DIR}/magadcs/py.typed)
set(magadcs_python_copies)
foreach(f ${magadcs_python_files})
  get_filename_component(n ${f} NAME)
  add_custom_command(OUTPUT ${magadcs_python_pkg}/${n} COMMAND ${CMAKE_COMMAND} -E copy_if_different ${f} ${magadcs_python_pkg}/${n}
                     DEPENDS ${f} COMMENT "magadcs python: ${n}" VERBATIM)
  list(APPEND magadcs_python_copies ${magadcs_python_pkg}/${n})
endforeach()
add_custom_target(magadcs_python_files ALL DEPENDS ${magadcs_python_copies})
add_dependencies(magadcs_core_py magadcs_python_files)

install(TARGETS magadcs_core_py LIBRARY DESTINATION ${MAGADCS_PYTHON_INSTALL_DIR}/magadcs COMPONENT python)
install(FILES ${magadcs_python_files} DESTINATION ${MAGADCS_PYTHON_INSTALL_DIR}/magadcs COMPONENT python)

# The pytest suite (python/tests): the package from the build tree, the command line for the
# comparisons with its JSON, the reference data of MAGADCS_SHARED_DIR (tests skip without it).
if(MAGADCS_BUILD_TESTS)
  add_test(NAME python_pytest
           COMMAND ${Python_EXECUTABLE} -m pytest -q -rs -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(python_pytest PROPERTIES LABELS python TIMEOUT 300
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;MAGADCS_CLI=$<TARGET_FILE:magadcs_cli>;MAGADCS_SHARED_DIR=${MAGADCS_SHARED_DIR};MAGADCS_GEOMAGNETISM_DIR=${MAGADCS_GEOMAGNETISM_DIR};MAGADCS_SOURCE_DIR=${PROJECT_SOURCE_DIR};MPLBACKEND=Agg")
endif()

# The module's overhead beside its C++ peers (bench/bench_python.cpp, bench/run_python_bench.sh).
if(MAGADCS_BUILD_BENCH)
  find_package(benchmark QUIET)
endif()
if(MAGADCS_BUILD_BENCH AND TARGET benchmark::benchmark)
  add_executable(bench_python ${PROJECT_SOURCE_DIR}/bench/bench_python.cpp)
  set_target_properties(bench_python PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
  target_link_libraries(bench_python PRIVATE magadcs magadcs_options benchmark::benchmark)
  target_compile_definitions(bench_python PRIVATE MAGADCS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    MAGADCS_PYTHON_DIR="${PROJECT_BINARY_DIR}/python" MAGADCS_CLI="$<TARGET_FILE:magadcs_cli>")
  add_dependencies(bench_python magadcs_core_py magadcs_cli)
endif()
