#pragma once
// Log lines every experiment command writes the same way: the model, the specimens and each run's summary.
#include <vector>

#include "experiments/model.hpp"
#include "experiments/run_result.hpp"
#include "experiments/specimen_source.hpp"

namespace aerobpm {

void log_model(const ModelSpec& m);
// Generates (or loads) the specimens of a source and logs each one's size and generation time.
std::vector<Specimen> make_specimens_logged(const SpecimenSource& source);
void log_summary(const RunSummary& s);

}  // namespace aerobpm
