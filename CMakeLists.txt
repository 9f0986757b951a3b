cmake_minimum_required(VERSION 3.18)
project(Tsunagi LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -fno-math-errno -DNDEBUG")
# Code for the build machine's own instruction set (7 % faster DEM contact loop). GCC then
# fuses multiply-adds where it can (its C++ default is -ffp-contract=fast), so results
# differ in the last bits from a build without it; every rank of a run uses the same
# binary, so MPI runs still agree to round-off. Turn it off to build on one machine for
# others (a cluster's login node for its compute nodes).
option(TSUNAGI_NATIVE "compile for this machine's CPU (-march=native)" ON)
if(TSUNAGI_NATIVE)
  add_compile_options(-march=native)
endif()
add_compile_options(-Wall -Wextra)

# Dependencies: Debian 12 packages only (see tools/setup.sh).
find_package(MPI REQUIRED COMPONENTS C CXX)
find_package(PkgConfig REQUIRED)
pkg_check_modules(PETSC REQUIRED IMPORTED_TARGET PETSc>=3.18)
pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET hdf5-openmpi)
# LibYAML (PETSc's own YAML reader): the options files are checked before PETSc reads them.
pkg_check_modules(YAML REQUIRED IMPORTED_TARGET yaml-0.1)
find_package(Catch2 2 REQUIRED)

find_program(SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT SYSTEM_PYTHON)
  message(FATAL_ERROR "Debian's /usr/bin/python3 is needed for the regression tests")
endif()

add_subdirectory(src/core)
add_subdirectory(src/fluid)
add_subdirectory(src/dem)
add_subdirectory(src/coupling)
add_subdirectory(app)

enable_testing()
add_subdirectory(tests)
add_subdirectory(benchmarks)

# The validation report, not a test: `cmake --build build --target validation` runs the
# validation cases at their report sizes one after the other and writes validation/report.md
# with its plots (see tools/validation.py --help; CTest runs its --quick subset).
add_custom_target(validation
  COMMAND bash -c ". tools/mpi_env.sh && exec \"$0\" tools/validation.py --tsunagi \"$1\" --work \"$2\""
          ${SYSTEM_PYTHON} $<TARGET_FILE:tsunagi> ${CMAKE_BINARY_DIR}/validation
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
  DEPENDS tsunagi
  USES_TERMINAL VERBATIM
  COMMENT "Validation report: validation/report.md")
