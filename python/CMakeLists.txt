# The Python module `aerobpm` (docs/python.md): bindings over the libraries the executable links, no logic of
# its own beyond turning arguments and results into Python objects. Built into <build>/python, so that
# PYTHONPATH=<build>/python /usr/bin/python3 -c "import aerobpm" works from the build tree.
pybind11_add_module(aerobpm_python MODULE
  aerobpm_module.cpp
  arrays.cpp
  bind_calibration.cpp
  bind_errors.cpp
  bind_experiments.cpp
  bind_specimen.cpp
  config_document.cpp
)
set_target_properties(aerobpm_python PROPERTIES OUTPUT_NAME aerobpm
                                                LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
target_link_libraries(aerobpm_python PRIVATE aerobpm_calibrate aerobpm_flags tomlplusplus::tomlplusplus)
