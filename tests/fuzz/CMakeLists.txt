# libFuzzer harnesses of the parsers (built with AEROBPM_FUZZ=ON, clang): fuzz_<name>.cpp with its seed corpus in
# corpus/<name>/. scripts/fuzz.sh builds and runs them; the smoke tests below (label slow) run each for 5 s.
foreach(name config curve evaluation_log specimen specimen_content)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE aerobpm_calibrate)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  # New inputs go to the first folder, a scratch one in the build tree: the corpus in the repository is only read.
  # Raw HDF5 bytes soon reach bugs of libhdf5's own decoder (docs/fuzzing.md): that corpus is only replayed.
  set(scratch ${CMAKE_CURRENT_BINARY_DIR}/smoke/${name})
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
                   ${scratch} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set_tests_properties(${test_name} PROPERTIES LABELS slow TIMEOUT 120)
endforeach()
target_link_libraries(fuzz_specimen PRIVATE hdf5::hdf5)  # H5Eset_auto2
target_link_libraries(fuzz_specimen_content PRIVATE hdf5::hdf5)  # writes the files it loads

# Writes the specimen seeds (corpus/specimen/) with the project's own writer.
add_executable(specimen_seeds specimen_seeds.cpp)
target_link_libraries(specimen_seeds PRIVATE aerobpm_kernel)
