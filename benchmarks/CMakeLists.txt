# Benchmarks are programs: built with the project, run by hand (see benchmarks/README.md),
# never part of the test suite.
add_executable(bench_fluid_pressure fluid_pressure/fluid_pressure.cpp)
target_link_libraries(bench_fluid_pressure PRIVATE tsunagi_fluid)

# The stability map of issue 7 (benchmarks/stability/run.py, about 7 minutes on 2 cores): where
# the time-step guard refuses a run against where a run blows up; writes stability.csv, .md and
# .png into benchmarks/stability. Not a test: `cmake --build build --target stability_map`.
add_custom_target(stability_map
  COMMAND bash -c ". tools/mpi_env.sh && exec \"$0\" benchmarks/stability/run.py --tsunagi \"$1\" --work \"$2\" --out \"$3\""
          ${SYSTEM_PYTHON} $<TARGET_FILE:tsunagi> ${CMAKE_BINARY_DIR}/stability ${CMAKE_SOURCE_DIR}/benchmarks/stability
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
  DEPENDS tsunagi
  USES_TERMINAL VERBATIM
  COMMENT "Stability map: benchmarks/stability/stability.md and stability.png")
