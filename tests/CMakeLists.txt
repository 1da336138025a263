find_package(Catch2 2 REQUIRED CONFIG)
include(Catch)

# A sanitized build runs 5-20 times slower (docs/testing.md): its tests get ten times the time before CTest stops
# them, so that what they report is the sanitizer's finding, not a timeout.
if(AEROBPM_SANITIZE OR AEROBPM_TSAN)
  set(timeout_factor 10)
else()
  set(timeout_factor 1)
endif()
math(EXPR catch_timeout "900 * ${timeout_factor}")
math(EXPR catch_slow_timeout "7200 * ${timeout_factor}")

# One test program per library; tests tagged [slow] get the CTest label "slow" and stay out of the default run, the
# others the program's name (ctest -L kernel_tests).
function(aerobpm_test_program name)
  add_executable(${name} ${ARGN} test_environment.cpp)
  target_link_libraries(${name} PRIVATE Catch2::Catch2WithMain aerobpm_calibrate aerobpm_source_tree)
  catch_discover_tests(${name} TEST_SPEC "~[slow]" PROPERTIES LABELS ${name} TIMEOUT ${catch_timeout})
  catch_discover_tests(${name} TEST_SPEC "[slow]" TEST_SUFFIX " (slow)" PROPERTIES LABELS slow
                       TIMEOUT ${catch_slow_timeout})
endfunction()

aerobpm_test_program(kernel_tests
  kernel/test_bond_law.cpp
  kernel/test_beam_bond.cpp
  kernel/test_determinism.cpp
  kernel/test_energy.cpp
  kernel/test_hard_cases.cpp
  kernel/test_time_step.cpp
  kernel/test_hertz_mindlin.cpp
  kernel/test_list_drift.cpp
  kernel/test_neighbor_list.cpp
  kernel/test_params.cpp
  kernel/test_ranks.cpp
  kernel/test_walls.cpp
)
aerobpm_test_program(io_tests
  io/test_output_files.cpp
  io/test_toml_document.cpp
)
aerobpm_test_program(specimen_tests
  specimen/test_specimen.cpp
  specimen/test_specimen_import.cpp
)
target_link_libraries(specimen_tests PRIVATE hdf5::hdf5)  # writes the hostile files it loads

aerobpm_test_program(calibrate_tests
  calibrate/test_config_defaults.cpp
  calibrate/test_cost.cpp
  calibrate/test_evaluation_log.cpp
  calibrate/test_first_simplex.cpp
  calibrate/test_global_design.cpp
  calibrate/test_inputs.cpp
  calibrate/test_jobs.cpp
  calibrate/test_joint_curves.cpp
  calibrate/test_measured_curve.cpp
  calibrate/test_modulus_step.cpp
  calibrate/test_optimizer.cpp
  calibrate/test_posterior.cpp
  calibrate/test_prediction.cpp
  calibrate/test_report.cpp
  calibrate/test_texture_analyser.cpp
  calibrate/test_uncertainty.cpp
  calibrate/test_valley_check.cpp
  calibrate/test_recovery.cpp
  calibrate/test_recovery_sweep.cpp
  calibrate/test_space_mapping.cpp
)
target_compile_definitions(calibrate_tests PRIVATE AEROBPM_EXECUTABLE="$<TARGET_FILE:aerobpm>")
target_link_libraries(calibrate_tests PRIVATE NLopt::nlopt)  # the first simplex, as NLopt makes it
add_dependencies(calibrate_tests aerobpm)  # the recovery sweep runs the command line

aerobpm_test_program(experiment_tests
  experiments/test_bending.cpp
  experiments/test_compression.cpp
  experiments/test_corner_matrix.cpp
  experiments/test_ensemble.cpp
  experiments/test_experiment_jobs.cpp
  experiments/test_export_job.cpp
  experiments/test_wall_material.cpp
)

add_test(NAME "calibration: killed and restarted, it resumes and ends like an uninterrupted run"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/calibrate/resume_test.sh $<TARGET_FILE:aerobpm>
                 ${CMAKE_CURRENT_SOURCE_DIR}/data/calibrate_resume.toml)
set_tests_properties("calibration: killed and restarted, it resumes and ends like an uninterrupted run"
                     PROPERTIES TIMEOUT 600)
add_test(NAME "calibration with CMA-ES: killed inside a generation and restarted, it ends like an uninterrupted run"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/calibrate/resume_test.sh $<TARGET_FILE:aerobpm>
                 ${CMAKE_CURRENT_SOURCE_DIR}/data/calibrate_resume_cmaes.toml)
set_tests_properties("calibration with CMA-ES: killed inside a generation and restarted, it ends like an uninterrupted run"
                     PROPERTIES TIMEOUT 600)

add_test(NAME "joint calibration: killed and restarted, it resumes and ends like an uninterrupted run"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/calibrate/resume_test.sh $<TARGET_FILE:aerobpm>
                 ${CMAKE_CURRENT_SOURCE_DIR}/data/calibrate_resume_joint.toml)
set_tests_properties("joint calibration: killed and restarted, it resumes and ends like an uninterrupted run"
                     PROPERTIES LABELS slow TIMEOUT 1200)

if(AEROBPM_PYTHON)  # the driver is a Python script (tomllib: Python >= 3.11)
  set(joint_test "joint calibration: at four known points the truth inside the 90 % intervals, each added curve (1 g/L, bending) narrowing or keeping them")
  add_test(NAME "${joint_test}"
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/calibrate/joint_determines.py
                   $<TARGET_FILE:aerobpm> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/joint_determines)
  set_tests_properties("${joint_test}" PROPERTIES LABELS slow TIMEOUT 7200 RUN_SERIAL TRUE)
endif()

add_test(NAME "study: a row per setting, errors against the reference, resumes without rerunning, partial report"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/calibrate/study_test.sh $<TARGET_FILE:aerobpm>
                 ${CMAKE_CURRENT_SOURCE_DIR}/data/study_small.toml)
set_tests_properties("study: a row per setting, errors against the reference, resumes without rerunning, partial report"
                     PROPERTIES TIMEOUT 600)

add_test(NAME "outputs: a failed overwrite keeps the old file, one run per folder, outputs checked before the run"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/experiments/output_safety_test.sh $<TARGET_FILE:aerobpm>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties("outputs: a failed overwrite keeps the old file, one run per folder, outputs checked before the run"
                     PROPERTIES TIMEOUT 600)

add_test(NAME "install: an installed tree, moved, runs and plots with its own scripts"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties("install: an installed tree, moved, runs and plots with its own scripts" PROPERTIES TIMEOUT 600)

add_test(NAME "hostile inputs: each refused with the culprit named (file, key or option, and the valid range)"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/hostile_inputs_test.sh $<TARGET_FILE:aerobpm> ${PROJECT_SOURCE_DIR})
set_tests_properties("hostile inputs: each refused with the culprit named (file, key or option, and the valid range)"
                     PROPERTIES TIMEOUT 600)

add_test(NAME "import: a LAMMPS data file that aerobpm did not write, every centre, bond and checksum as the script wrote it"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/specimen/lammps_import_test.sh $<TARGET_FILE:aerobpm> ${PROJECT_SOURCE_DIR})
set_tests_properties("import: a LAMMPS data file that aerobpm did not write, every centre, bond and checksum as the script wrote it"
                     PROPERTIES TIMEOUT 120)

add_test(NAME "ParaView: its Xdmf3 reader opens a specimen's and a compression's XDMF files, counts and ranges as in the HDF5"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/paraview/paraview_test.sh $<TARGET_FILE:aerobpm> ${PROJECT_SOURCE_DIR})
set_tests_properties("ParaView: its Xdmf3 reader opens a specimen's and a compression's XDMF files, counts and ranges as in the HDF5"
                     PROPERTIES LABELS slow TIMEOUT 600)

# Over MPI ranks (docs/cluster.md): the same results for any number of ranks, and the faults of a job. The
# compression, bending and the item faults are short enough for the default suite; the rest is slow (several mpirun
# launches of a calibration, a study and a profile).
if(AEROBPM_MPI)
  set(ranks_test ${CMAKE_CURRENT_SOURCE_DIR}/parallel/ranks_test.sh)
  set(ranks_faults ${CMAKE_CURRENT_SOURCE_DIR}/parallel/ranks_faults_test.sh)
  add_test(NAME "ranks: a compression of 3 specimens and a bending of 3 beams over 1, 2 and 3 ranks are bitwise those without mpirun"
           COMMAND bash ${ranks_test} $<TARGET_FILE:aerobpm> ${PROJECT_SOURCE_DIR} "compress bend")
  add_test(NAME "ranks: profile, study, calibrate (its posterior too) and predict with bands over 1, 2 and 3 ranks are bitwise those without mpirun"
           COMMAND bash ${ranks_test} $<TARGET_FILE:aerobpm> ${PROJECT_SOURCE_DIR} "profile study calibrate")
  add_test(NAME "ranks: a failing item is named with its rank, the finished round kept; spare ranks exit cleanly"
           COMMAND bash ${ranks_faults} $<TARGET_FILE:aerobpm> ${PROJECT_SOURCE_DIR} "item spare")
  add_test(NAME "ranks: a killed rank ends the job, its log intact, resumed over other ranks like an uninterrupted run"
           COMMAND bash ${ranks_faults} $<TARGET_FILE:aerobpm> ${PROJECT_SOURCE_DIR} kill)
  set_tests_properties("ranks: a compression of 3 specimens and a bending of 3 beams over 1, 2 and 3 ranks are bitwise those without mpirun"
                       "ranks: a failing item is named with its rank, the finished round kept; spare ranks exit cleanly"
                       PROPERTIES TIMEOUT 600)
  set_tests_properties("ranks: profile, study, calibrate (its posterior too) and predict with bands over 1, 2 and 3 ranks are bitwise those without mpirun"
                       "ranks: a killed rank ends the job, its log intact, resumed over other ranks like an uninterrupted run"
                       PROPERTIES LABELS slow TIMEOUT 3600)
  # docs/cluster.md's Slurm recipe on a single-node Slurm started by the test (root, slurm-wlm and munge).
  add_test(NAME "slurm: a calibration submitted with sbatch over 2 ranks (srun --mpi=pmix, mpirun) is bitwise the one without Slurm"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/parallel/slurm_test.sh $<TARGET_FILE:aerobpm> ${PROJECT_SOURCE_DIR})
  set_tests_properties("slurm: a calibration submitted with sbatch over 2 ranks (srun --mpi=pmix, mpirun) is bitwise the one without Slurm"
                       PROPERTIES LABELS slow TIMEOUT 1800 RUN_SERIAL TRUE)
  # Sanitized: Open MPI leaves its MPI_Init allocations to the exit, and its components are unloaded before
  # LeakSanitizer reads their stacks (named only by the slow unwinder, through Debian's libraries without frame
  # pointers). Leaks through Open MPI's libraries are suppressed; every other leak, address and undefined behaviour
  # is still reported.
  if(AEROBPM_SANITIZE)
    set_tests_properties("ranks: a compression of 3 specimens and a bending of 3 beams over 1, 2 and 3 ranks are bitwise those without mpirun"
                         "ranks: profile, study, calibrate (its posterior too) and predict with bands over 1, 2 and 3 ranks are bitwise those without mpirun"
                         "ranks: a failing item is named with its rank, the finished round kept; spare ranks exit cleanly"
                         "ranks: a killed rank ends the job, its log intact, resumed over other ranks like an uninterrupted run"
                         "slurm: a calibration submitted with sbatch over 2 ranks (srun --mpi=pmix, mpirun) is bitwise the one without Slurm"
                         PROPERTIES ENVIRONMENT
                         "ASAN_OPTIONS=fast_unwind_on_malloc=0;LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/parallel/lsan_openmpi.supp")
  endif()
endif()

# The Python module's tests (tests/python, pytest under the interpreter the module is built for), one CTest
# test per file; they compare with the command line's own outputs.
if(AEROBPM_PYTHON)
  foreach(area errors specimens compress cost posterior joint leaks examples)
    set(name "python: tests/python/test_${area}.py")
    add_test(NAME "${name}" COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                                    ${CMAKE_CURRENT_SOURCE_DIR}/python/test_${area}.py)
    set_tests_properties("${name}" PROPERTIES TIMEOUT 300 ENVIRONMENT
                         "PYTHONPATH=${CMAKE_BINARY_DIR}/python;AEROBPM_EXECUTABLE=$<TARGET_FILE:aerobpm>")
  endforeach()
endif()

# The timeouts of the tests added here (the shell and Python tests), scaled like the Catch2 tests' above.
if(NOT timeout_factor EQUAL 1)
  get_property(added_tests DIRECTORY PROPERTY TESTS)
  foreach(t IN LISTS added_tests)
    get_test_property("${t}" TIMEOUT timeout)
    if(timeout)
      math(EXPR timeout "${timeout} * ${timeout_factor}")
      set_tests_properties("${t}" PROPERTIES TIMEOUT ${timeout})
    endif()
  endforeach()
endif()
