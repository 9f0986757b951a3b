# DEM: contact models (and later the particle store, neighbour search, walls, integrator).
# Knows nothing of the fluid.
add_library(tsunagi_dem
  contact/damping.cpp
  contact/registry.cpp
  contact/rolling_registry.cpp
  contact/cohesion_registry.cpp
  particle_store.cpp
  halo.cpp
  neighbor_list.cpp
  sources.cpp
  particle_file_checks.cpp
  dem_skin.cpp
  source_count.cpp
  dem_checkpoint.cpp
  dem_bridges.cpp
  dem_friction.cpp
  dem_cohesion_rolling.cpp
  agglomerates.cpp
  bed_height.cpp
  particle_finite.cpp
  contact_output.cpp
  dem_heat.cpp
  wall_heat.cpp
  dem_frozen.cpp
  frozen_conduction.cpp
  dem_input.cpp
  dem_seed_walls.cpp
  dem_lists.cpp
  dem_bodies.cpp
  mesh_walls.cpp
  dem_time_step.cpp
  dem_diagnostics.cpp
  dem_pairs.cpp
  dem_solver.cpp)
target_include_directories(tsunagi_dem PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(tsunagi_dem PUBLIC tsunagi_core)
