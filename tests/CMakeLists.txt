# Kernel tests are GoogleTest typed tests over every Kokkos backend enabled in the linked
# Kokkos (tests/backends.hpp); host tests need no Kokkos.
find_package(GTest REQUIRED)
find_package(Threads REQUIRED)

add_library(rolldem_test_main STATIC kokkos_test_main.cpp)
target_link_libraries(rolldem_test_main PUBLIC rolldem_setup GTest::gtest)

function(rolldem_add_kernel_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE rolldem_test_main rolldem_warnings)
  add_test(NAME ${name} COMMAND ${name})
  # Tiny scenes over 1e5 steps: spinning OpenMP waits make them 10x slower on a shared machine
  # (test_rolling_sphere took 701 s at load 8 with them); results are the same either way.
  set_tests_properties(${name} PROPERTIES ENVIRONMENT OMP_WAIT_POLICY=passive)
endfunction()

function(rolldem_add_host_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest GTest::gtest_main rolldem_warnings)
  add_test(NAME ${name} COMMAND ${name})
endfunction()

# One line per test program (append yours):
rolldem_add_host_test(test_scene test_scene.cpp)
target_link_libraries(test_scene PRIVATE rolldem_scene)
target_compile_definitions(test_scene PRIVATE ROLLDEM_TEST_SCENES="${CMAKE_CURRENT_SOURCE_DIR}/scenes")
# LAMMPS data files into particles, and packs with image counters (host, seconds).
rolldem_add_host_test(test_lammps_data test_lammps_data.cpp)
target_link_libraries(test_lammps_data PRIVATE rolldem_scene)
# `rolldem import lammps-data` end to end: packs written and loaded, bad files refused with exit
# status 2 and nothing written (a few seconds).
add_test(NAME import_lammps COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_import_lammps.sh $<TARGET_FILE:rolldem>)
rolldem_add_kernel_test(test_render test_render.cpp)
target_link_libraries(test_render PRIVATE rolldem_render)
rolldem_add_kernel_test(test_contact_law test_contact_law.cpp)
rolldem_add_kernel_test(test_stages test_stages.cpp)

rolldem_add_kernel_test(test_collision test_collision.cpp)
rolldem_add_kernel_test(test_hooke test_hooke.cpp)
rolldem_add_kernel_test(test_neighbor_list test_neighbor_list.cpp)
rolldem_add_kernel_test(test_integrator test_integrator.cpp)
rolldem_add_kernel_test(test_rolling_sphere test_rolling_sphere.cpp)
rolldem_add_kernel_test(test_backends_agree test_backends_agree.cpp)
rolldem_add_kernel_test(test_force_launches test_force_launches.cpp)
rolldem_add_kernel_test(test_watchdog test_watchdog.cpp)
# End to end: the retaining-wall experiment on its --quick settings (label slow: not under sanitizers).
add_test(NAME quick_push COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_quick_push.sh $<TARGET_FILE:rolldem> ${PROJECT_SOURCE_DIR})
set_tests_properties(quick_push PROPERTIES LABELS slow TIMEOUT 900)
# Stability stress tests; the sweeps and 1e5-step runs are a test of their own, labelled slow
# (not under sanitizers).
add_executable(test_stability test_stability.cpp)
target_link_libraries(test_stability PRIVATE rolldem_test_main rolldem_warnings)
add_test(NAME test_stability COMMAND test_stability --gtest_filter=Stability/*:StabilityGrids.*)
add_test(NAME test_stability_long COMMAND test_stability --gtest_filter=StabilityLong/*)
set_tests_properties(test_stability_long PROPERTIES LABELS slow TIMEOUT 900)
# Their OpenMP runs are of a few particles, ~10 parallel regions per step: on a loaded machine
# spinning worker threads steal the cores they wait for (measured: 8.2 s vs 2.5 s passive for
# one test). Passive waiting changes no result.
set_tests_properties(test_stability test_stability_long test_watchdog PROPERTIES
  ENVIRONMENT OMP_WAIT_POLICY=passive)
rolldem_add_kernel_test(test_checkpoint test_checkpoint.cpp)
# Interrupted runs (SIGTERM, SIGKILL, SIGINT) resume to byte-identical outputs (Serial). About
# 25 s in Release, but seven runs take over 15 min under the sanitizers: label slow, as above.
add_test(NAME resume COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_resume.sh $<TARGET_FILE:rolldem> ${PROJECT_SOURCE_DIR})
set_tests_properties(resume PROPERTIES LABELS slow TIMEOUT 600)
rolldem_add_host_test(test_run_checkpoint test_run_checkpoint.cpp)
target_link_libraries(test_run_checkpoint PRIVATE rolldem_app)
# The checkpoint reader fuzzed in process (fuzz/fuzz_checkpoint.cpp): a fixed, seeded set of
# damaged copies of a real checkpoint of tests/scenes/vtk.toml's 151 spheres, every one refused
# as damaged (or, resealed, refused or read without a crash). 60,000 inputs, about 30 s in
# Release (docs/results.md), labelled slow; the sanitizer build runs 1,000 of its own.
add_executable(fuzz_checkpoint ${PROJECT_SOURCE_DIR}/fuzz/fuzz_checkpoint.cpp)
target_link_libraries(fuzz_checkpoint PRIVATE rolldem_app rolldem_warnings)
add_test(NAME checkpoint_fuzz COMMAND fuzz_checkpoint ${CMAKE_CURRENT_SOURCE_DIR}/scenes/vtk.toml
  60000 26 ${CMAKE_CURRENT_BINARY_DIR}/checkpoint_fuzz)
set_tests_properties(checkpoint_fuzz PROPERTIES LABELS slow TIMEOUT 600)
add_test(NAME checkpoint_fuzz_short COMMAND fuzz_checkpoint
  ${CMAKE_CURRENT_SOURCE_DIR}/scenes/vtk.toml 1000 27 ${CMAKE_CURRENT_BINARY_DIR}/checkpoint_fuzz_short)
# Damaged files through the command line: a damaged checkpoint.bin refused (exit 2, the folder
# unchanged) with the previous one offered and --from-previous resuming from it to the
# uninterrupted run's outputs; a seeded set of damaged checkpoints, series.csv and .pvd files
# refused; a pack with a NaN refused by `rolldem render`. A few seconds in Release; slow under
# the sanitizers, so labelled slow.
add_test(NAME damaged_files COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_damaged_files.sh $<TARGET_FILE:rolldem> ${PROJECT_SOURCE_DIR})
set_tests_properties(damaged_files PROPERTIES LABELS slow TIMEOUT 600)
# The watchdog through the command line: an unstable run stops with exit status 3, a stable one
# is unchanged by it (a few seconds).
add_test(NAME watchdog_run COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_watchdog_run.sh $<TARGET_FILE:rolldem> ${PROJECT_SOURCE_DIR})
# The bad-scene corpus through the command line (exit status 2, message, nothing written): ~190
# process starts, a minute in Release; the parser itself sees the same corpus under the
# sanitizers in test_scene, so this one is labelled slow.
add_test(NAME bad_input COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_bad_input.sh $<TARGET_FILE:rolldem> ${PROJECT_SOURCE_DIR})
set_tests_properties(bad_input PROPERTIES LABELS slow TIMEOUT 600)
# The wall-speed bias the main job prints, from hand-made study tables (a script, no binary).
add_test(NAME wall_speed_bias COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_wall_speed_bias.sh ${PROJECT_SOURCE_DIR})
# scripts/plot_fig5.sh on folders without variants: its own message and status 1, before
# gnuplot (a script, no binary; under a second).
add_test(NAME plot_fig5_no_variants COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_plot_fig5.sh ${PROJECT_SOURCE_DIR})
# A saved pack is reused when the packing stages are unchanged, made again when they changed or
# with --repack (six small packs: ~7 s in Release; slow under the sanitizers, so labelled slow).
add_test(NAME pack_reuse COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_pack_reuse.sh $<TARGET_FILE:rolldem> ${PROJECT_SOURCE_DIR})
set_tests_properties(pack_reuse PROPERTIES LABELS slow TIMEOUT 600)
# The validation's front, records and sweep table (host); `rolldem validate` end to end: every
# case passes at the defaults, and a coarse step makes it fail (exit 1). ~20 s in Release; slow
# under the sanitizers, so labelled slow.
rolldem_add_host_test(test_validation test_validation.cpp)
target_link_libraries(test_validation PRIVATE rolldem_validate rolldem_app)
add_test(NAME validate_run COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_validate_run.sh $<TARGET_FILE:rolldem>)
set_tests_properties(validate_run PROPERTIES LABELS slow TIMEOUT 900)
# The installed tool in a temporary prefix: --version, an installed example from another
# folder, the error contract (seconds).
add_test(NAME install COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_install.sh ${CMAKE_BINARY_DIR})
# `rolldem bench backends` on the Fig. 1 scene (seconds).
add_test(NAME bench_backends COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_bench_backends.sh $<TARGET_FILE:rolldem> ${PROJECT_SOURCE_DIR})
set_tests_properties(bench_backends PROPERTIES ENVIRONMENT OMP_WAIT_POLICY=passive)
rolldem_add_kernel_test(test_precision test_precision.cpp)
target_link_libraries(test_precision PRIVATE rolldem_validate)
# The VTK writer: byte layout, .pvd, a running simulation's frame against its state and a
# brute-force contact count (seconds).
rolldem_add_kernel_test(test_vtk_output test_vtk_output.cpp)
target_link_libraries(test_vtk_output PRIVATE rolldem_app)
# Its files read back with VTK's Python module (skipped, exit 77, where no Python has it:
# scripts/test.sh installs python3-vtk9 when root). Six seconds in Release, two runs of a
# 151-sphere scene; minutes under the sanitizers (which see the writer in test_vtk_output), so
# labelled slow.
add_test(NAME vtk_roundtrip COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_vtk_roundtrip.sh $<TARGET_FILE:rolldem> ${PROJECT_SOURCE_DIR})
set_tests_properties(vtk_roundtrip PROPERTIES LABELS slow TIMEOUT 600 SKIP_RETURN_CODE 77
  ENVIRONMENT OMP_WAIT_POLICY=passive)
# Time per VTK frame: `vtk_write_time 30 5` is the 27,000-sphere measurement of docs/results.md;
# here a 1,000-sphere smoke run.
add_executable(vtk_write_time vtk_write_time.cpp)
target_link_libraries(vtk_write_time PRIVATE rolldem_app rolldem_warnings)
add_test(NAME vtk_write_time COMMAND vtk_write_time 10 2)
set_tests_properties(vtk_write_time PROPERTIES ENVIRONMENT OMP_WAIT_POLICY=passive)
# docs/first-scene.md done as it says, on examples/first_scene.toml (4 s in Release; labelled
# slow: the sanitizers see the same code in the other run tests).
add_test(NAME first_scene COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_first_scene.sh $<TARGET_FILE:rolldem> ${PROJECT_SOURCE_DIR})
set_tests_properties(first_scene PROPERTIES LABELS slow ENVIRONMENT OMP_WAIT_POLICY=passive)
# What `rolldem run` prints against what it writes: each stage's kernel line (a push's is the
# moving-wall kernel summary.json names), finished folders' checkpoint.bin, plausibility
# warnings (5 s in Release; labelled slow like first_scene).
add_test(NAME run_messages COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_run_messages.sh $<TARGET_FILE:rolldem> ${PROJECT_SOURCE_DIR})
set_tests_properties(run_messages PROPERTIES LABELS slow ENVIRONMENT OMP_WAIT_POLICY=passive)
# A pack written by hand from docs/outputs.md's description loads and runs (seconds).
add_test(NAME hand_pack COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_hand_pack.sh $<TARGET_FILE:rolldem> ${PROJECT_SOURCE_DIR})
set_tests_properties(hand_pack PROPERTIES ENVIRONMENT OMP_WAIT_POLICY=passive)
# docs/timings.md and README.md's command table are those docs/data/timings.csv renders to.
add_test(NAME timings_doc COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/timings.sh check)
# [generate] size distributions: the old form's recorded cloud, each distribution's sample
# moments against the requested truncated ones, mixtures by number and mass, the refusals, the
# example scene (host, about a second).
rolldem_add_host_test(test_size_distribution test_size_distribution.cpp)
target_link_libraries(test_size_distribution PRIVATE rolldem_scene)
target_compile_definitions(test_size_distribution PRIVATE ROLLDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# examples/graded_deposit.toml --quick: runs and reports its generated size distribution
# against the requested one (under a second in Release).
add_test(NAME graded_deposit COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_graded_deposit.sh $<TARGET_FILE:rolldem> ${PROJECT_SOURCE_DIR})
set_tests_properties(graded_deposit PROPERTIES ENVIRONMENT OMP_WAIT_POLICY=passive)
# The MPI layer's pure geometry (parallel/decomposition.hpp): no MPI, no Kokkos (milliseconds).
rolldem_add_host_test(test_decomposition test_decomposition.cpp)
target_link_libraries(test_decomposition PRIVATE rolldem_parallel)
# The ghost-exchange plan and its pack/unpack kernels in one process, every backend: a pile split
# into 2 to 8 sub-domains against brute force (no MPI, no Simulation: links Kokkos only; ~1 s).
add_executable(test_ghost_plan test_ghost_plan.cpp kokkos_test_main.cpp)
target_link_libraries(test_ghost_plan PRIVATE rolldem_parallel GTest::gtest rolldem_warnings)
add_test(NAME test_ghost_plan COMMAND test_ghost_plan)
set_tests_properties(test_ghost_plan PROPERTIES ENVIRONMENT OMP_WAIT_POLICY=passive)
# The MPI layer under mpirun: 1, 2 and 4 ranks exchange the ghosts of a pile and check them;
# bad grids refused with exit 2; `rolldem run` on 2 ranks refused (not decomposed yet), on one
# an ordinary run (ROLLDEM_MPI only; about 10 s).
if(ROLLDEM_MPI)
  add_executable(mpi_smoke mpi_smoke.cpp)
  target_link_libraries(mpi_smoke PRIVATE rolldem_parallel_mpi rolldem_warnings)
  add_test(NAME mpi_smoke COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_mpi_smoke.sh
    $<TARGET_FILE:mpi_smoke> ${MPIEXEC_EXECUTABLE} $<TARGET_FILE:rolldem> ${PROJECT_SOURCE_DIR})
  set_tests_properties(mpi_smoke PROPERTIES TIMEOUT 300)
  # Simulations decomposed over 2 and 4 ranks against one rank (tests/mpi_simulation.cpp).
  add_executable(mpi_simulation mpi_simulation.cpp)
  target_link_libraries(mpi_simulation PRIVATE rolldem_setup rolldem_parallel_mpi rolldem_warnings)
  add_test(NAME mpi_simulation COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_mpi_simulation.sh
    $<TARGET_FILE:mpi_simulation> ${MPIEXEC_EXECUTABLE})
  set_tests_properties(mpi_simulation PROPERTIES TIMEOUT 600)
  # `mpirun -np 2|4 rolldem run` end to end: the quick retaining wall, an ensemble against one
  # rank, the rolling spheres, VTK, refusals (about 45 s in Release; label slow: the quick scene's
  # pushes take many minutes under the sanitizers, which run mpi_simulation instead).
  add_test(NAME mpi_run COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_mpi_run.sh
    $<TARGET_FILE:rolldem> ${MPIEXEC_EXECUTABLE} ${PROJECT_SOURCE_DIR})
  set_tests_properties(mpi_run PROPERTIES LABELS slow TIMEOUT 900)
endif()
# Migration in one process, every backend and precision: a pile's leavers packed with every field
# of the particle field list and assembled at their new owners (links Kokkos only; ~1 s).
add_executable(test_migration test_migration.cpp kokkos_test_main.cpp)
target_link_libraries(test_migration PRIVATE rolldem_parallel GTest::gtest rolldem_warnings)
add_test(NAME test_migration COMMAND test_migration)
set_tests_properties(test_migration PROPERTIES ENVIRONMENT OMP_WAIT_POLICY=passive)
# kernels/ and the MPI-free part of parallel/ hold no MPI symbol; without ROLLDEM_MPI neither does
# rolldem (nm; a second).
set(no_mpi_files $<TARGET_FILE:rolldem_core> $<TARGET_FILE:rolldem_parallel>)
if(NOT ROLLDEM_MPI)
  list(APPEND no_mpi_files $<TARGET_FILE:rolldem>)
endif()
add_test(NAME no_mpi_symbols COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_no_mpi_symbols.sh ${no_mpi_files})
# Contact histories by partner global id in one process, every backend, double and mixed: records
# seen from each particle, re-attached to a list built afresh after a shuffle, bit for bit as the
# kernels' own permuted transfer (links Kokkos only; ~1 s).
add_executable(test_pair_histories test_pair_histories.cpp kokkos_test_main.cpp)
target_link_libraries(test_pair_histories PRIVATE rolldem_parallel GTest::gtest rolldem_warnings)
add_test(NAME test_pair_histories COMMAND test_pair_histories)
set_tests_properties(test_pair_histories PROPERTIES ENVIRONMENT OMP_WAIT_POLICY=passive)
# Periodic boundaries: pairs across faces bit for bit as inside, momentum, re-entry, checkpoints.
rolldem_add_kernel_test(test_periodic test_periodic.cpp)
target_link_libraries(test_periodic PRIVATE rolldem_render)
# Fixed particles ([[groups]] fixed = true): held in place, carrying the others, no slots between them.
rolldem_add_kernel_test(test_fixed test_fixed.cpp)
# Binned profiles (kernels/profiles.hpp): hand computation, sum rules, periodic faces.
rolldem_add_kernel_test(test_profiles test_profiles.cpp)
# The [profiles] section's keys and errors (host).
rolldem_add_host_test(test_profiles_scene test_profiles_scene.cpp)
target_link_libraries(test_profiles_scene PRIVATE rolldem_scene)
# A scene with [profiles] writes profiles.csv with the documented header (one without: none),
# and a resumed run continues it byte for byte.
add_test(NAME profiles_run COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_profiles_run.sh $<TARGET_FILE:rolldem> ${PROJECT_SOURCE_DIR})
# examples/periodic_chute.toml --quick: the fixed base held, the flow wrapped across the faces.
add_test(NAME periodic_chute COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_periodic_chute.sh $<TARGET_FILE:rolldem> ${PROJECT_SOURCE_DIR})
set_tests_properties(periodic_chute PROPERTIES LABELS slow TIMEOUT 600)
