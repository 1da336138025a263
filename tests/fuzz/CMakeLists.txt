# libFuzzer harnesses of the parsers (built with AEROBPM_FUZZ=ON, clang): fuzz_<name>.cpp with its seed corpus in
# corpus/<name>/. scripts/fuzz.sh builds and runs them; the smoke tests below (label slow) run each for 5 s.
foreach(name config curve evaluation_log import_csv import_lammps specimen specimen_content)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE aerobpm_calibrate aerobpm_source_tree)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  # New inputs go to the first folder, a scratch one in the build tree: the corpus in the repository is only read.
  # Raw HDF5 bytes soon reach bugs of libhdf5's own decoder (docs/fuzzing.md): that corpus is only replayed.
  set(scratch ${CMAKE_CURRENT_BINARY_DIR}/smoke/${name})
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  if(name STREQUAL "specimen")
    set(corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus/specimen)  # HDF5 files: written below, not kept in git
  endif()
  file(MAKE_DIRECTORY ${scratch})
  if(name STREQUAL "specimen")
    set(test_name "fuzz: ${name} parser, its corpus replayed")
    set(run -runs=0)
  else()
    set(test_name "fuzz: ${name} parser, 5 s over its corpus")
    set(run -max_total_time=5)
  endif()
  add_test(NAME ${test_name}
           COMMAND fuzz_${name} ${run} -rss_limit_mb=2048 -timeout=10 -artifact_prefix=${scratch}/
                   ${scratch} ${corpus})
  set_tests_properties(${test_name} PROPERTIES LABELS slow TIMEOUT 120)
endforeach()
target_link_libraries(fuzz_specimen PRIVATE hdf5::hdf5)  # H5Eset_auto2
target_link_libraries(fuzz_specimen_content PRIVATE hdf5::hdf5)  # writes the files it loads

# The specimen corpus is HDF5, kept out of git: written at build time by the project's own writer (specimen_seeds),
# then edited into the hostile files the fuzzer found (hostile_specimens.py, with Debian's h5py).
add_executable(specimen_seeds specimen_seeds.cpp)
target_link_libraries(specimen_seeds PRIVATE aerobpm_specimen)
set(specimen_corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus/specimen)
add_custom_command(OUTPUT ${specimen_corpus}/three_particles.h5
                   COMMAND specimen_seeds ${specimen_corpus}
                   COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/hostile_specimens.py ${specimen_corpus}
                   DEPENDS specimen_seeds ${CMAKE_CURRENT_SOURCE_DIR}/hostile_specimens.py
                   COMMENT "Writing the specimen corpus of the fuzz harnesses")
add_custom_target(specimen_corpus DEPENDS ${specimen_corpus}/three_particles.h5)
add_dependencies(fuzz_specimen specimen_corpus)
add_dependencies(fuzz_specimen_content specimen_corpus)
target_compile_definitions(fuzz_specimen_content PRIVATE AEROBPM_SPECIMEN_CORPUS="${specimen_corpus}")
