# Files and formats: strict TOML configs, HDF5 datasets, XDMF descriptions, SHA-256 (nettle), atomic files and output sets,
# folder and file locks, the handler of SIGINT / SIGTERM.
# It reads the kernel's parameter declarations (kernel/params.hpp) and writes its Vec3 arrays (kernel/vec3.hpp).
add_library(aerobpm_io
  atomic_file.cpp
  config.cpp
  folder_lock.cpp
  hdf5_file.cpp
  interrupt.cpp
  sha256.cpp
  text.cpp
  toml_document.cpp
  xdmf.cpp
)
target_link_libraries(aerobpm_io PUBLIC aerobpm_flags aerobpm_kernel fmt::fmt
                      PRIVATE tomlplusplus::tomlplusplus hdf5::hdf5_cpp hdf5::hdf5 PkgConfig::NETTLE)
