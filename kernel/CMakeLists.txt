# The DEM core: particles, bonds and their laws, contacts, walls, neighbour lists, the time step and the step loop,
# the ranks. No files or formats here (io/) and no specimen generator (specimen/).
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
  simulation.cpp
  time_step.cpp
  walls.cpp
)
target_link_libraries(aerobpm_kernel PUBLIC aerobpm_flags Eigen3::Eigen OpenMP::OpenMP_CXX fmt::fmt)
# The ranks' transport: MPI, or the build without it (kernel/ranks_transport.hpp).
if(AEROBPM_MPI)
  target_sources(aerobpm_kernel PRIVATE ranks_mpi.cpp)
  target_link_libraries(aerobpm_kernel PRIVATE MPI::MPI_CXX)
else()
  target_sources(aerobpm_kernel PRIVATE ranks_serial.cpp)
endif()
