# Virtual experiments on the kernel: each turns a run into a curve.
add_library(aerobpm_experiments
  bending.cpp
  bending_config.cpp
  bending_job.cpp
  compression.cpp
  compression_config.cpp
  compression_job.cpp
  curve.cpp
  experiment_config.cpp
  export_job.cpp
  model.cpp
  model_file.cpp
  outputs.cpp
  progress.cpp
  run_length.cpp
  run_log.cpp
  run_result.cpp
  specimen_source.cpp
  subprocess.cpp
  wall_materials.cpp
  warnings.cpp
)
target_link_libraries(aerobpm_experiments PUBLIC aerobpm_specimen aerobpm_io spdlog::spdlog)
