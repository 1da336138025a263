cmake_minimum_required(VERSION 3.22)
project(aerobpm VERSION 0.1.0 LANGUAGES C CXX)  # C: FindHDF5 probes with a C compiler

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(AEROBPM_TESTS "Build the Catch2 test suite" ON)
option(AEROBPM_BENCHMARKS "Build the Google Benchmark programs" ON)
option(AEROBPM_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(AEROBPM_NATIVE "Optimise for the build machine's CPU (-march=native)" ON)
option(AEROBPM_FUZZ "Build the libFuzzer harnesses of the parsers (tests/fuzz/; clang only, implies the sanitizers)" OFF)
# A sanitized module would not load into Debian's unsanitized interpreter.
if(AEROBPM_SANITIZE OR AEROBPM_FUZZ)
  set(python_default OFF)
else()
  set(python_default ON)
endif()
option(AEROBPM_PYTHON "Build the Python module (import aerobpm; pybind11-dev, python3-dev; docs/python.md)"
       ${python_default})
if(AEROBPM_FUZZ AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "AEROBPM_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_C_COMPILER=clang-14")
endif()
option(AEROBPM_TSAN "Build with ThreadSanitizer (clang, LLVM's libomp; docs/testing.md)" OFF)
if(AEROBPM_TSAN AND (NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang" OR AEROBPM_SANITIZE OR AEROBPM_FUZZ))
  # GCC's libgomp synchronises in ways ThreadSanitizer does not see, and TSan excludes ASan.
  message(FATAL_ERROR "AEROBPM_TSAN needs clang (-DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_C_COMPILER=clang-14) and "
                      "neither AEROBPM_SANITIZE nor AEROBPM_FUZZ")
endif()

find_package(Eigen3 3.4 REQUIRED CONFIG)
find_package(OpenMP REQUIRED)
find_package(NLopt REQUIRED CONFIG)
find_package(pagmo REQUIRED CONFIG)
find_package(HDF5 REQUIRED COMPONENTS C CXX)
find_package(tomlplusplus REQUIRED CONFIG)
find_package(CLI11 REQUIRED CONFIG)
find_package(spdlog REQUIRED CONFIG)
find_package(fmt REQUIRED CONFIG)
# SHA-256 of the files a result depends on (io/sha256.cpp): Debian nettle-dev.
find_package(PkgConfig REQUIRED)
pkg_check_modules(NETTLE REQUIRED IMPORTED_TARGET nettle)
# MPI is optional: with it, `mpirun -np R aerobpm ...` spreads a command's independent work over R ranks
# (kernel/ranks.hpp, docs/cluster.md); without it the same commands run in one process, with the same results.
if(NOT DEFINED AEROBPM_MPI OR AEROBPM_MPI)
  find_package(MPI COMPONENTS CXX)
endif()
option(AEROBPM_MPI "Spread commands over MPI ranks (needs an MPI, e.g. Debian's libopenmpi-dev)" ${MPI_CXX_FOUND})
if(AEROBPM_MPI AND NOT MPI_CXX_FOUND)
  message(FATAL_ERROR "AEROBPM_MPI is on but CMake found no MPI for C++: install libopenmpi-dev (scripts/setup.sh) "
                      "or configure with -DAEROBPM_MPI=OFF")
endif()
message(STATUS "aerobpm: MPI ${AEROBPM_MPI}")
if(AEROBPM_PYTHON)
  # Debian's interpreter, the one with python3-numpy: another python3 first on PATH (pyenv, a venv) may lack it.
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module is built for and tested with")
  find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 2.6 REQUIRED CONFIG)
endif()

# Warnings and optimisation flags shared by every target of the project.
add_library(aerobpm_flags INTERFACE)
target_compile_options(aerobpm_flags INTERFACE -Wall -Wextra -Wpedantic)
# The bond loop's 64-byte packs (kernel/simd.hpp) only pass between always-inline functions of one binary, so
# GCC's note that their calling convention differs without AVX-512 does not apply.
target_compile_options(aerobpm_flags INTERFACE -Wno-psabi)
# Arithmetic as written: GCC contracts a*b+c into FMA in C++ even in ISO mode, differently depending on what got
# inlined where, so the same expression could round differently in two places (the kernel and a test checking
# it, the pack and the one-by-one bond loops). Off, every result is reproducible from the source alone.
target_compile_options(aerobpm_flags INTERFACE -ffp-contract=off)
# A target with the property AEROBPM_BASELINE_ISA keeps the distribution's instruction set (calibrate/CMakeLists.txt
# says which one and why).
if(AEROBPM_NATIVE AND NOT AEROBPM_SANITIZE AND NOT AEROBPM_FUZZ AND NOT AEROBPM_TSAN)
  target_compile_options(aerobpm_flags INTERFACE
    $<$<AND:$<CONFIG:Release>,$<NOT:$<BOOL:$<TARGET_PROPERTY:AEROBPM_BASELINE_ISA>>>>:-march=native>)
endif()
if(AEROBPM_SANITIZE OR AEROBPM_FUZZ)
  target_compile_options(aerobpm_flags INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                  -fno-sanitize-recover=undefined)
  target_link_options(aerobpm_flags INTERFACE -fsanitize=address,undefined)
  # Eigen stops trusting malloc's 16-byte alignment under AddressSanitizer and over-allocates to align by hand;
  # pagmo's CMA-ES, built without it, frees such blocks with free() (a false "free of a non-malloc'ed address").
  # ASan's malloc aligns to 16 bytes as glibc's does: tell Eigen so, and both sides allocate alike.
  target_compile_definitions(aerobpm_flags INTERFACE EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()
if(AEROBPM_TSAN)
  target_compile_options(aerobpm_flags INTERFACE -fsanitize=thread -fno-omit-frame-pointer)
  target_link_options(aerobpm_flags INTERFACE -fsanitize=thread)
endif()
if(AEROBPM_FUZZ)
  # Coverage feedback for libFuzzer in every library a harness links; the harnesses add the fuzzer's main.
  target_compile_options(aerobpm_flags INTERFACE -fsanitize=fuzzer-no-link)
endif()
target_include_directories(aerobpm_flags INTERFACE ${PROJECT_SOURCE_DIR})
target_compile_definitions(aerobpm_flags INTERFACE AEROBPM_VERSION="${PROJECT_VERSION}")
# Tests, benchmarks and fuzz harnesses read the repository's configs and data; the product itself knows no source
# path: it finds its plotting scripts beside itself (share/aerobpm/scripts, experiments/subprocess.cpp).
add_library(aerobpm_source_tree INTERFACE)
target_compile_definitions(aerobpm_source_tree INTERFACE AEROBPM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_subdirectory(kernel)
add_subdirectory(io)
add_subdirectory(specimen)
add_subdirectory(experiments)
add_subdirectory(calibrate)
add_subdirectory(app)
add_subdirectory(scripts)
if(AEROBPM_PYTHON)
  # The module links the same static libraries as the executable, so they are position-independent; without
  # semantic interposition the compiler still inlines and optimises across their functions as before.
  set(aerobpm_libraries aerobpm_kernel aerobpm_io aerobpm_specimen aerobpm_experiments aerobpm_calibrate)
  set_target_properties(${aerobpm_libraries} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    foreach(library IN LISTS aerobpm_libraries)
      target_compile_options(${library} PRIVATE -fno-semantic-interposition)
    endforeach()
  endif()
  add_subdirectory(python)
endif()

if(AEROBPM_TESTS OR AEROBPM_FUZZ)
  enable_testing()
endif()
if(AEROBPM_TESTS)
  add_subdirectory(tests)
endif()
if(AEROBPM_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(AEROBPM_BENCHMARKS)
  add_subdirectory(bench)
endif()
