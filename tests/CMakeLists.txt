# Tier 1: closed-form unit tests. Tier 2: MPI tests at 1, 2 and 3 ranks. Tier 3: regression
# cases that run the tsunagi executable and compare with analytic or published data.
set(TSUNAGI_TEST_ENV
  "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")

add_executable(unit_tests unit/main.cpp unit/test_expression.cpp unit/test_options.cpp unit/test_options_files.cpp
                          unit/test_limiters.cpp unit/test_contact.cpp unit/test_sources.cpp
                          unit/test_neighbor_list.cpp unit/test_projection_kernels.cpp unit/test_drag.cpp
                          unit/test_interpolation.cpp unit/test_heat_transfer.cpp unit/test_boundary.cpp
                          unit/test_liquid_bridge.cpp unit/test_walls.cpp
                          unit/test_tangential_linear.cpp unit/test_tangential_mindlin.cpp unit/test_gas_gap.cpp
                          unit/test_normal_adhesive.cpp
                          unit/test_checkpoint_checks.cpp unit/test_rolling_cohesion_registry.cpp
                          unit/test_step_limits.cpp unit/test_grid_layout.cpp unit/test_bodies.cpp
                          unit/test_mesh_walls.cpp)
target_link_libraries(unit_tests PRIVATE tsunagi_fluid tsunagi_dem tsunagi_coupling Catch2::Catch2)
add_test(NAME unit COMMAND unit_tests "[unit]")
set_tests_properties(unit PROPERTIES TIMEOUT 120)

add_executable(mpi_tests unit/main.cpp mpi/test_projection.cpp mpi/test_particle_store.cpp
                         mpi/test_solid_projection.cpp mpi/test_dem_embedding.cpp mpi/test_les.cpp
                         mpi/test_key_order.cpp)
target_link_libraries(mpi_tests PRIVATE tsunagi_fluid tsunagi_dem tsunagi_coupling Catch2::Catch2)
foreach(n 1 2 3)
  add_test(NAME mpi_np${n}
           COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${n} --oversubscribe
                   $<TARGET_FILE:mpi_tests> "[mpi]")
  set_tests_properties(mpi_np${n} PROPERTIES TIMEOUT 300 PROCESSORS ${n}
                       ENVIRONMENT "${TSUNAGI_TEST_ENV}")
endforeach()

# The gas solver's coupling hooks (void fraction and its rate, particle drag) against closed
# forms, on 1 and 2 ranks.
add_executable(fluid_coupling_tests unit/main.cpp mpi/test_fluid_coupling.cpp)
target_link_libraries(fluid_coupling_tests PRIVATE tsunagi_fluid Catch2::Catch2)
foreach(n 1 2)
  add_test(NAME fluid_coupling_np${n}
           COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${n} --oversubscribe
                   $<TARGET_FILE:fluid_coupling_tests> "[mpi]")
  set_tests_properties(fluid_coupling_np${n} PROPERTIES TIMEOUT 120 PROCESSORS ${n}
                       ENVIRONMENT "${TSUNAGI_TEST_ENV}")
endforeach()

# Regression cases: each script runs tsunagi and checks its output against a reference.
set(REGRESSION_DIR ${CMAKE_CURRENT_SOURCE_DIR}/regression)
function(tsunagi_regression name script timeout)
  add_test(NAME ${name}
           COMMAND ${SYSTEM_PYTHON} ${REGRESSION_DIR}/${script} --tsunagi $<TARGET_FILE:tsunagi>
                   --work ${CMAKE_BINARY_DIR}/regression/${name} ${ARGN})
  set_tests_properties(${name} PROPERTIES TIMEOUT ${timeout} ENVIRONMENT "${TSUNAGI_TEST_ENV}")
endfunction()

# The repository stands alone: no path out of it, its reference tables described and
# checked, and a missing table fails the tests that read it.
tsunagi_regression(standalone standalone.py 300 --unit-tests $<TARGET_FILE:unit_tests>)
# docs/options.md is what the option registry declares (tools/options_doc.py --check).
add_test(NAME options_doc COMMAND ${SYSTEM_PYTHON} ${CMAKE_SOURCE_DIR}/tools/options_doc.py
         --tsunagi $<TARGET_FILE:tsunagi> --check)
set_tests_properties(options_doc PROPERTIES TIMEOUT 120 ENVIRONMENT "${TSUNAGI_TEST_ENV}")

tsunagi_regression(cavity_re100 cavity.py 900 --re 100)
# Re 1000 (128^2 cells to 40 s, about 3 minutes) is in the validation report only (tools/validation.py,
# the `validation` target), which keeps the suite under 20 minutes on 2 cores.
tsunagi_regression(bad_input bad_input.py 300)
# PETSc solver options, HDF5 files and grid sizes refused in one line; a signal's bug-report
# line; gas and particle blow-ups stopped at their first non-finite value, on 1 and 2 ranks.
tsunagi_regression(bad_state bad_state.py 300)
set_tests_properties(bad_state PROPERTIES PROCESSORS 2)
tsunagi_regression(bad_options_files bad_options_files.py 300)
tsunagi_regression(output_files output_files.py 300)
tsunagi_regression(taylor_green taylor_green.py 300)
tsunagi_regression(poiseuille poiseuille.py 300)
tsunagi_regression(duct duct.py 300)
tsunagi_regression(mpi_cavity mpi_cavity.py 300)
set_tests_properties(mpi_cavity PROPERTIES PROCESSORS 2)
tsunagi_regression(poiseuille_implicit poiseuille.py 300 --viscous implicit)
# Solid bodies in the gas (volume penalization): a penalized channel against Poiseuille (second
# order, 1 and 2 ranks), a moving body, the Schaefer-Turek cylinder at Re 20 (about 45 s).
tsunagi_regression(bodies bodies.py 600)
set_tests_properties(bodies PROPERTIES PROCESSORS 2)
tsunagi_regression(dem_basic dem_basic.py 600)
tsunagi_regression(dem_settle dem_settle.py 900)
tsunagi_regression(dem_mpi dem_mpi.py 600)
# -dem_source_count: N particles from the lattice and random sources on 1 and 2 ranks, refusals.
tsunagi_regression(dem_source_count dem_source_count.py 300)
set_tests_properties(dem_source_count PROPERTIES PROCESSORS 2)
set_tests_properties(dem_mpi PROPERTIES PROCESSORS 2)
tsunagi_regression(dem_walls dem_walls.py 600)
tsunagi_regression(dem_cohesion dem_cohesion.py 600)
# JKR and DMT adhesive contacts: the JKR sticking velocity of the energy balance, pull-off forces.
tsunagi_regression(dem_jkr dem_jkr.py 300)
# Adding a contact model touches src/dem/contact/ alone (jkr, dmt).
tsunagi_regression(model_footprint model_footprint.py 60)
tsunagi_regression(dem_bridges dem_bridges.py 300)
tsunagi_regression(dem_agglomerates dem_agglomerates.py 120)
tsunagi_regression(dem_coarse_grain dem_coarse_grain.py 300)
tsunagi_regression(dem_cylinder dem_cylinder.py 400)
# -dem_contact_output: Hertz forces, velocity Verlet from the files, a bed's weight, 1 = 2 ranks.
tsunagi_regression(dem_contact_output dem_contact_output.py 300)
set_tests_properties(dem_contact_output PROPERTIES PROCESSORS 2)
set_tests_properties(dem_cylinder PROPERTIES PROCESSORS 2)
# STL mesh walls: inclines, one contact over shared edges and a vertex, a drum, a conveyor, 1 = 2 ranks.
tsunagi_regression(dem_mesh_walls dem_mesh_walls.py 300)
# Closed STL meshes as bodies: a cube mesh = the box body, an icosphere against the sphere, particles on it.
tsunagi_regression(mesh_bodies mesh_bodies.py 300)
set_tests_properties(dem_mesh_walls PROPERTIES PROCESSORS 2)
set_tests_properties(dem_coarse_grain PROPERTIES PROCESSORS 2)
tsunagi_regression(dem_shear dem_shear.py 600)
set_tests_properties(dem_shear PROPERTIES PROCESSORS 2)
set_tests_properties(dem_agglomerates PROPERTIES PROCESSORS 2)
set_tests_properties(dem_bridges PROPERTIES PROCESSORS 2)
tsunagi_regression(gas_heat gas_heat.py 300)
# The LES subgrid heat flux: the decay of a temperature mode across Couette flow gives alpha + nu_t/Pr_t.
tsunagi_regression(les_heat les_heat.py 300)
set_tests_properties(les_heat PROPERTIES PROCESSORS 2)
set_tests_properties(gas_heat PROPERTIES PROCESSORS 2)
tsunagi_regression(coupled_heat coupled_heat.py 300)
set_tests_properties(coupled_heat PROPERTIES PROCESSORS 2)
tsunagi_regression(dem_conduction dem_conduction.py 300)
set_tests_properties(dem_conduction PROPERTIES PROCESSORS 2)
# Conduction through the gas near contacts (Cheng-Yu-Zulli model B): held pairs and walls against a
# quadrature of the model, a packed bed's k_eff against Zehner-Schluender at k_s/k_g 10 and 100,
# 1 = 2 ranks, coarse grains (the sweep to 1000 and the real-stiffness bed: the validation report).
tsunagi_regression(dem_gas_conduction dem_gas_conduction.py 300)
set_tests_properties(dem_gas_conduction PROPERTIES PROCESSORS 2)
# Thermal patches of walls for particles and gas: T(t) and flux patches against closed forms
# and their energy balance, h in the monitor, 1 = 2 ranks, a restart, refusals.
tsunagi_regression(wall_heat_patches wall_heat_patches.py 300)
set_tests_properties(wall_heat_patches PROPERTIES PROCESSORS 2)
# Frozen mechanics: a settled bed's conductance network against the held bed, the schemes'
# orders, energy, 1 = 2 ranks, restart, refusals.
tsunagi_regression(dem_frozen_conduction dem_frozen_conduction.py 300)
set_tests_properties(dem_frozen_conduction PROPERTIES PROCESSORS 2)
# A bubbling bed's bed-to-wall h (a hot side-wall patch) against Molerus & Wirth (1997): one
# velocity for 1 s with a wide band (the model's h is well below the correlation: the
# validation report has the three velocities, 1 vs 2 ranks and the reasons).
tsunagi_regression(bed_wall_heat bed_wall_heat.py 400 --ratios 2.5 --end-time 1.0 --window-from 0.4
                   --tolerance 0.75)
set_tests_properties(bed_wall_heat PROPERTIES PROCESSORS 2)
tsunagi_regression(coupled_packed_heating coupled_packed_heating.py 300)
tsunagi_regression(coupled_drying coupled_drying.py 300)
tsunagi_regression(heat_examples heat_examples.py 300)
set_tests_properties(heat_examples PROPERTIES PROCESSORS 2)
tsunagi_regression(dem_chung_ooi dem_chung_ooi.py 600)
# The sticking regime of Chung & Ooi's tests 5, 6 and 8 for each Mindlin law: against the FEM
# curve (mindlin_deresiewicz) and each law's own reference integrator; passivity.
tsunagi_regression(dem_chung_ooi_sticking dem_chung_ooi_sticking.py 600)
# The batched and the scalar pair kernel agree for every combination of contact models.
tsunagi_regression(dem_pair_kernels dem_pair_kernels.py 600)
# The linear spring with friction: no-slip and sliding impacts on a wall and of a pair (both kernels),
# the DEM step of a stiff tangential spring, an incline.
tsunagi_regression(dem_linear_friction dem_linear_friction.py 300)
tsunagi_regression(coupled_settling coupled_settling.py 600)
tsunagi_regression(coupled_packed_bed coupled_packed_bed.py 600)
tsunagi_regression(coupled_mpi coupled_mpi.py 600)
# bed_height_99 and bed_height_grid of a packed bed with three particles above it, 1 = 2 ranks.
tsunagi_regression(coupled_bed_height coupled_bed_height.py 300)
set_tests_properties(coupled_bed_height PROPERTIES PROCESSORS 2)
set_tests_properties(coupled_mpi PROPERTIES PROCESSORS 2)
tsunagi_regression(coupled_stability coupled_stability.py 600)
tsunagi_regression(coupled_jet_bed coupled_jet_bed.py 900)
set_tests_properties(coupled_jet_bed PROPERTIES PROCESSORS 2)
tsunagi_regression(coupled_fluidization coupled_fluidization.py 900 --curve-only)
# Bubbling beds against experiment: the jet bed of Tsuji et al. (1993) with its linear spring (the
# bubble period, rise and pressure spectrum against the measured scatter of packings) and one
# bubble from a gas pulse into a bed at U_mf against Davidson-Harrison run in the validation
# report only (tools/validation.py: jet_bed_bubbles, single_bubble_2d/3d): 108 and 117 s of both
# cores each in the fresh-clone run of 2026-12-25, which took the suite to 1337 s against its
# 20 minutes. tools/bubbles.py itself is tested by `bubbles` below.
# The Muller et al. (2008) MRI bubbling bed, U0 = 0.6 m/s on 2 ranks, averaged over 1-2 s: void
# fraction and particle velocity across the width within mean + 3 sigma of 12 measured 1 s averages
# (the script's docstring), the pressure drop against the weight, particles and solid volume kept,
# and the first 0.02 s on 1 and 2 ranks the same to round-off. 85-240 s on the 2 cores.
tsunagi_regression(muller2008 muller2008.py 600)
set_tests_properties(muller2008 PROPERTIES PROCESSORS 2)
tsunagi_regression(restart restart.py 600)
set_tests_properties(restart PROPERTIES PROCESSORS 2)
# Damaged, edited and foreign checkpoints refused in one line, their checksums, a full disk.
tsunagi_regression(bad_checkpoint bad_checkpoint.py 300)
set_tests_properties(bad_checkpoint PROPERTIES PROCESSORS 2)
# -average_from: averages.h5 against closed forms, a hand computation, a coupled bed, restarts.
tsunagi_regression(averages averages.py 300)
set_tests_properties(averages PROPERTIES PROCESSORS 2)
# tools/bubbles.py: synthetic 2D and 3D bubbles of known size and speed, a merger, a pressure
# signal of known frequency; a short jet bed end to end.
tsunagi_regression(bubbles bubbles.py 300)
# The output: every XDMF DataItem names an HDF5 dataset of its shape, case.xmf shows gas and
# particles at each time; 2-rank output equals 1-rank output; ParaView opens case.xmf (skipped
# without pvpython: exit status 77).
tsunagi_regression(xdmf_check xdmf_check.py 300)
tsunagi_regression(output_mpi output_mpi.py 300)
set_tests_properties(output_mpi PROPERTIES PROCESSORS 2)
tsunagi_regression(paraview_render paraview_render.py 300)
set_tests_properties(paraview_render PROPERTIES SKIP_RETURN_CODE 77)
# The validation report's short subset (tools/validation.py --quick; the full report is the
# `validation` target, not a test).
tsunagi_regression(validation_quick validation_quick.py 300)
# Memory per particle and per cell (summary.json), -heat false costing nothing, tools/tradeoff.py.
tsunagi_regression(scene_cost scene_cost.py 600)
# -fluid_equation_of_state ideal_gas: open and closed heated channels (mass, p_th, expansion,
# 1 = 2 ranks), and with particles (gas mass balance, the packed bed's pressure drop).
tsunagi_regression(low_mach low_mach.py 300)
set_tests_properties(low_mach PROPERTIES PROCESSORS 2)
tsunagi_regression(low_mach_bed low_mach_bed.py 300)
# Fuzz findings kept as cases: particle files with a byte-order mark, in UTF-16, with control bytes.
tsunagi_regression(fuzz_findings fuzz_findings.py 120)
# Fuzzing, briefly (tests/fuzz/README.md): 50 000 inputs to each libFuzzer harness (the
# expression parser, the particle CSV reader, the options-file and checkpoint checks), then 150 bad command lines and files for
# tsunagi, all from fixed seeds; any crash, hang, sanitizer report, PETSc/HDF5 trace or
# silently accepted bad value fails it. Labelled fuzz: `ctest -L fuzz` runs it alone.
add_test(NAME fuzz_brief COMMAND bash ${CMAKE_SOURCE_DIR}/tests/fuzz/fuzz_brief.sh $<TARGET_FILE:tsunagi>
                                 ${CMAKE_BINARY_DIR}/fuzz 50000 150)
set_tests_properties(fuzz_brief PROPERTIES LABELS fuzz TIMEOUT 600 PROCESSORS 2
                     ENVIRONMENT "${TSUNAGI_TEST_ENV};PYTHON=${SYSTEM_PYTHON}")
