#pragma once
// Log lines every experiment command writes the same way: the model, the specimens and each run's summary.
#include <vector>

#include "experiments/ensemble.hpp"
#include "experiments/model.hpp"
#include "experiments/run_result.hpp"
#include "experiments/specimen_source.hpp"

namespace aerobpm {

void log_model(const ModelSpec& m);
// Generates (or loads) the specimens of a source and logs each one's size and generation time.
std::vector<Specimen> make_specimens_logged(const SpecimenSource& source);
void log_summary(const RunSummary& s);
// How long the runs of an ensemble took and how they were spread (ranks, threads).
void log_ensemble_time(std::size_t runs, double wall_seconds, bool side_by_side, const Ranks& ranks);
template <class Run>
void log_ensemble_time(const Ensemble<Run>& e, const Ranks& ranks) {
  log_ensemble_time(e.runs.size(), e.wall_seconds, e.parallel_specimens, ranks);
}

}  // namespace aerobpm
