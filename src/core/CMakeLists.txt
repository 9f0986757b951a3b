# Core: options, errors, output helpers, run loop. Knows no physics.
add_library(tsunagi_core
  checkpoint.cpp
  checkpoint_case.cpp
  checkpoint_verify.cpp
  checkpoint_write.cpp
  options.cpp
  options_files.cpp
  options_yaml.cpp
  option_repeats.cpp
  error.cpp
  expression.cpp
  expression_samples.cpp
  finite_check.cpp
  heat_patches.cpp
  indexed_options.cpp
  bodies.cpp
  stl_reader.cpp
  closed_mesh.cpp
  memory.cpp
  output.cpp
  progress.cpp
  step_limits.cpp
  run_loop.cpp)
target_include_directories(tsunagi_core PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(tsunagi_core PUBLIC PkgConfig::PETSC PkgConfig::HDF5 PkgConfig::YAML MPI::MPI_CXX)
# The code version a checkpoint records: git describe at configure time, if there is a git.
execute_process(COMMAND git describe --always --dirty --tags WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE TSUNAGI_CODE_VERSION OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT TSUNAGI_CODE_VERSION)
  set(TSUNAGI_CODE_VERSION "unknown")
endif()
set_source_files_properties(checkpoint.cpp PROPERTIES COMPILE_DEFINITIONS TSUNAGI_CODE_VERSION="${TSUNAGI_CODE_VERSION}")
