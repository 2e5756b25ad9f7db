cmake_minimum_required(VERSION 3.18)
project(handsim VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Debian's Simbody 3.7 is built WITHOUT NDEBUG, and SimTK::CacheEntryInfo
# (StateImpl.h) changes layout under NDEBUG: every TU that includes Simbody
# headers must be compiled without NDEBUG or it crashes in realizeTopology().
# We keep the optimisation level and drop NDEBUG from every configuration;
# model/simbody.h also refuses to compile if NDEBUG is defined.
foreach(cfg RELEASE RELWITHDEBINFO MINSIZEREL)
  string(REPLACE "-DNDEBUG" "" CMAKE_CXX_FLAGS_${cfg} "${CMAKE_CXX_FLAGS_${cfg}}")
endforeach()

option(HANDSIM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(HANDSIM_BUILD_BENCH "Build the Google Benchmark suite" ON)
option(HANDSIM_FUZZ "libFuzzer targets for the URDF and config loaders (clang; tests/fuzz/)" OFF)

find_package(Simbody REQUIRED CONFIG)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(SUNDIALS REQUIRED)
find_package(urdfdom REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Qhull REQUIRED)
find_package(nlohmann_json 3.2 REQUIRED)  # Debian nlohmann-json3-dev (header-only)

include(cmake/handsim_warnings.cmake)

# CVODE lives in a shared library of its own (sim/sundials/cvode_backend.h):
# Debian's libSimTKmath.so exports the old SUNDIALS 2.x bundled with CPodes
# (N_VNew_Serial, N_VClone, denseGETRF, ...), whose symbols interpose on
# SUNDIALS 6's when both are linked. Static SUNDIALS archives + --exclude-libs
# keep SUNDIALS 6 private to this library.
add_library(handsim_cvode SHARED sim/sundials/cvode_backend.cpp)
target_include_directories(handsim_cvode PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(handsim_cvode PRIVATE
  SUNDIALS::cvode_static SUNDIALS::nvecserial_static
  SUNDIALS::sunlinsoldense_static SUNDIALS::sunmatrixdense_static)
target_link_options(handsim_cvode PRIVATE -Wl,--exclude-libs,ALL)
handsim_warnings(handsim_cvode)

# One static library per layer, each linking only the layers below it (docs/architecture.md;
# tests/layering_check.sh fails on an include that goes up or sideways):
#   model <- sim <- {contact, control} ; model <- perception ; all <- experiments <- the CLI
# `handsim` is the whole library (an interface target over the top layer).
file(GLOB HANDSIM_MODEL_SOURCES CONFIGURE_DEPENDS model/*.cpp)
file(GLOB HANDSIM_SIM_SOURCES CONFIGURE_DEPENDS sim/*.cpp)
file(GLOB HANDSIM_CONTACT_SOURCES CONFIGURE_DEPENDS contact/*.cpp)
file(GLOB HANDSIM_CONTROL_SOURCES CONFIGURE_DEPENDS control/*.cpp)
file(GLOB HANDSIM_PERCEPTION_SOURCES CONFIGURE_DEPENDS perception/*.cpp)
file(GLOB HANDSIM_EXPERIMENTS_SOURCES CONFIGURE_DEPENDS experiments/*.cpp experiments/kinds/*.cpp)
list(FILTER HANDSIM_EXPERIMENTS_SOURCES EXCLUDE REGEX ".*/main\\.cpp$")

function(handsim_layer name)
  cmake_parse_arguments(L "" "" "SOURCES;LAYERS;LIBS" ${ARGN})
  add_library(handsim_${name} STATIC ${L_SOURCES})
  target_include_directories(handsim_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${Simbody_INCLUDE_DIR})
  target_compile_options(handsim_${name} PUBLIC -UNDEBUG)
  target_compile_definitions(handsim_${name} PUBLIC HANDSIM_VERSION="${PROJECT_VERSION}")
  foreach(layer ${L_LAYERS})
    target_link_libraries(handsim_${name} PUBLIC handsim_${layer})
  endforeach()
  target_link_libraries(handsim_${name} PUBLIC ${L_LIBS})
  handsim_warnings(handsim_${name})
endfunction()

handsim_layer(model SOURCES ${HANDSIM_MODEL_SOURCES}
  LIBS SimTKsimbody SimTKmath SimTKcommon Eigen3::Eigen ${urdfdom_LIBRARIES} yaml-cpp)
target_include_directories(handsim_model PUBLIC ${urdfdom_INCLUDE_DIRS})
# The source tree's path is compiled into one file only (model/data_files.cpp, the
# fallback for shipped data files); the rest of the library does not depend on it.
set_property(SOURCE model/data_files.cpp APPEND PROPERTY COMPILE_DEFINITIONS HANDSIM_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
handsim_layer(sim SOURCES ${HANDSIM_SIM_SOURCES} LAYERS model LIBS handsim_cvode)
handsim_layer(contact SOURCES ${HANDSIM_CONTACT_SOURCES} LAYERS sim model)
if(Qhull_FOUND)
  target_link_libraries(handsim_contact PUBLIC Qhull::qhullcpp Qhull::qhull_r)
  target_compile_definitions(handsim_contact PUBLIC HANDSIM_HAVE_QHULL=1)
endif()
handsim_layer(control SOURCES ${HANDSIM_CONTROL_SOURCES} LAYERS sim model)
handsim_layer(perception SOURCES ${HANDSIM_PERCEPTION_SOURCES} LAYERS model)
handsim_layer(experiments SOURCES ${HANDSIM_EXPERIMENTS_SOURCES} LAYERS contact control perception sim model
  LIBS CLI11::CLI11 nlohmann_json::nlohmann_json)
add_library(handsim INTERFACE)
target_link_libraries(handsim INTERFACE handsim_experiments)

# Git revision for run metadata.
execute_process(COMMAND git rev-parse --short HEAD
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
  OUTPUT_VARIABLE HANDSIM_GIT_REV OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT HANDSIM_GIT_REV)
  set(HANDSIM_GIT_REV "unknown")
endif()
# only on the files that write it: a new revision recompiles these, not the whole library
set_source_files_properties(experiments/runner.cpp experiments/main.cpp PROPERTIES COMPILE_DEFINITIONS "HANDSIM_GIT_REV=\"${HANDSIM_GIT_REV}\"")

add_executable(handsim_cli experiments/main.cpp)
set_target_properties(handsim_cli PROPERTIES OUTPUT_NAME handsim)
target_link_libraries(handsim_cli PRIVATE handsim)
handsim_warnings(handsim_cli)

if(HANDSIM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(HANDSIM_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(HANDSIM_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()

# `cmake --install`: the program and the files it reads at run time (model/data_files.h
# finds them in PREFIX/share/handsim beside PREFIX/bin/handsim, so no source tree is needed).
include(GNUInstallDirs)
set_target_properties(handsim_cli PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS handsim_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS handsim_cvode LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY plots/ DESTINATION ${CMAKE_INSTALL_DATADIR}/handsim/plots FILES_MATCHING PATTERN "*.py" PATTERN "figures" EXCLUDE)
install(FILES contact/materials.yaml DESTINATION ${CMAKE_INSTALL_DATADIR}/handsim/contact)
install(FILES experiments/view_template.html DESTINATION ${CMAKE_INSTALL_DATADIR}/handsim/experiments)

# Python module `handsim` (python/, docs/python.md): built when pybind11 is found (Debian's
# pybind11-dev), with Debian's python3 unless Python_EXECUTABLE says otherwise. The package
# lands in BUILD/python/handsim (PYTHONPATH=BUILD/python) and installs into
# PREFIX/${HANDSIM_PYTHON_INSTALL_DIR}. The module is a shared object, so the static layers
# are compiled position-independent when it is built.
option(HANDSIM_BUILD_PYTHON "Build the Python module (needs pybind11)" ON)
if(HANDSIM_BUILD_PYTHON)
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python for the handsim module")
  endif()
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 CONFIG QUIET)
  if(pybind11_FOUND)
    add_subdirectory(python)
  else()
    message(STATUS "handsim: pybind11 not found, the Python module is not built (apt-get install pybind11-dev)")
  endif()
endif()
