#pragma once
// An input file that cannot be read or whose content is wrong (a specimen, a result, a curve, another tool's
// CSV or LAMMPS file, a calibration log): what() names the file and the line, dataset or attribute. Configs
// have their own ConfigError (config.hpp); a file that cannot be written is a std::runtime_error.
#include <stdexcept>

namespace aerobpm {

class InputFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace aerobpm
