# The `aerobpm` executable: it parses options, reads the config, calls one library function per command and
# prints what it did. Every command's logic lives in the libraries (kernel, io, specimen, experiments, calibrate).
add_executable(aerobpm
  main.cpp
  common.cpp
  cmd_bend.cpp
  cmd_calibrate.cpp
  cmd_compress.cpp
  cmd_curve_from_texture.cpp
  cmd_distance.cpp
  cmd_export.cpp
  cmd_generate.cpp
  cmd_import.cpp
  cmd_predict.cpp
  cmd_profile.cpp
  cmd_study.cpp
)
target_link_libraries(aerobpm PRIVATE aerobpm_calibrate CLI11::CLI11 spdlog::spdlog)

# bin/aerobpm with its one shared library (calibrate's search methods) in lib/, found relative to it.
set_target_properties(aerobpm PROPERTIES INSTALL_RPATH "$ORIGIN/../lib")
install(TARGETS aerobpm aerobpm_search RUNTIME DESTINATION bin LIBRARY DESTINATION lib)
