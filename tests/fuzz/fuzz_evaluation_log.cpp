// Fuzzes the calibration log reader (parse_evaluation_log, what a resumed calibration reads from log.csv). The
// input's first line is taken as the fingerprint line, so that the rows behind it are reached; the parameter
// names are those of the paper's law. What it accepts must be safe to resume from: the complete part is a
// prefix of the text, and every simplex row's cost is the sum of its two parts.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "calibrate/evaluation_log.hpp"
#include "tests/fuzz/fuzz_check.hpp"

using namespace aerobpm;
using aerobpm::fuzz::check;
using aerobpm::fuzz::refused_or_ok;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  static const std::vector<std::string> names = {"yield_strain", "softening_ratio", "interlocking_ratio"};
  static const std::string prefix = "# aerobpm calibration log; fingerprint ";
  const std::string first = text.substr(0, text.find('\n'));
  const std::string fp = first.starts_with(prefix) ? first.substr(prefix.size()) : "0123456789abcdef";
  refused_or_ok([&] {
    std::size_t complete = 0;
    const std::vector<Evaluation> entries = parse_evaluation_log(text, "log.csv", fp, names, &complete);
    check(complete <= text.size(), "the complete part is longer than the log");
    check(complete == text.size() || complete == 0 || text[complete - 1] == '\n',
          "the complete part does not end with a line");
    for (const Evaluation& e : entries) {
      check(e.params.size() == names.size(), "a row has the wrong number of parameters");
      if (e.stage == "simplex") check(e.cost == e.cost_load + e.cost_unload, "an edited simplex row was accepted");
    }
  });
  return 0;
}
