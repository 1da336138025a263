# Virtual experiments on the kernel: each turns a run into a curve.
add_library(aerobpm_experiments
  bending.cpp
  bending_config.cpp
  compression.cpp
  compression_config.cpp
  curve.cpp
  model.cpp
  outputs.cpp
  progress.cpp
  specimen_source.cpp
)
target_link_libraries(aerobpm_experiments PUBLIC aerobpm_kernel spdlog::spdlog)
