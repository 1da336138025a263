# Sources of the specimen generator (part of aerobpm_kernel).
set(AEROBPM_SPECIMEN_SOURCES
  specimen/bonding.cpp
  specimen/cylinder.cpp
  specimen/generator.cpp
  specimen/material.cpp
  specimen/packing.cpp
  specimen/spatial_order.cpp
  specimen/specimen_config.cpp
  specimen/specimen_export.cpp
  specimen/specimen_import.cpp
  specimen/specimen_io.cpp
)
