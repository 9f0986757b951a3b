# Core: options, errors, output helpers, run loop. Knows no physics.
add_library(tsunagi_core
  checkpoint.cpp
  options.cpp
  error.cpp
  expression.cpp
  expression_samples.cpp
  heat_patches.cpp
  memory.cpp
  output.cpp
  progress.cpp
  run_loop.cpp)
target_include_directories(tsunagi_core PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(tsunagi_core PUBLIC PkgConfig::PETSC PkgConfig::HDF5 MPI::MPI_CXX)
