include(specimen/sources.cmake)

add_library(aerobpm_kernel
  bond_forces.cpp
  bond_law.cpp
  bonds.cpp
  cell_grid.cpp
  energy.cpp
  hertz_mindlin.cpp
  list_drift.cpp
  neighbor_list.cpp
  params.cpp
  particles.cpp
  ranks.cpp
  row_sum_bound.cpp
  simulation.cpp
  time_step.cpp
  walls.cpp
  io/atomic_file.cpp
  io/config.cpp
  io/folder_lock.cpp
  io/hdf5_file.cpp
  io/sha256.cpp
  io/toml_document.cpp
  io/xdmf.cpp
  ${AEROBPM_SPECIMEN_SOURCES}
)
target_link_libraries(aerobpm_kernel PUBLIC aerobpm_flags Eigen3::Eigen OpenMP::OpenMP_CXX fmt::fmt
                      PRIVATE tomlplusplus::tomlplusplus hdf5::hdf5_cpp hdf5::hdf5)
# The ranks' transport: MPI, or the build without it (kernel/ranks_transport.hpp).
if(AEROBPM_MPI)
  target_sources(aerobpm_kernel PRIVATE ranks_mpi.cpp)
  target_link_libraries(aerobpm_kernel PRIVATE MPI::MPI_CXX)
else()
  target_sources(aerobpm_kernel PRIVATE ranks_serial.cpp)
endif()
