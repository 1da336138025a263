#include "app/common.hpp"

#include "experiments/model.hpp"

namespace aerobpm::cli {

std::string experiment_keys_help(const std::string& experiment_keys) {
  return "Config tables and keys (units in the names):\n\n[specimen] config = \"<generator config>\", seeds = [..] "
         "(or files = [\"specimen.h5\", ..])\n[output] directory, measured_curve\n\n" +
         experiment_keys + "\n" + describe_model_keys();
}

}  // namespace aerobpm::cli
