# The specimen: the generator (material, packing, bonding, spatial order), its config, its HDF5/XDMF files, and
# the import and export of other programs' files.
add_library(aerobpm_specimen
  bonding.cpp
  cylinder.cpp
  generator.cpp
  material.cpp
  packing.cpp
  spatial_order.cpp
  specimen_config.cpp
  specimen_export.cpp
  specimen_import.cpp
  specimen_io.cpp
)
target_link_libraries(aerobpm_specimen PUBLIC aerobpm_kernel aerobpm_io)
