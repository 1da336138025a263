#pragma once
// Result files of a virtual experiment, written as one set (io/atomic_file.hpp: every file to its temporary, all
// renamed when all are complete, so a failed run leaves the previous run's set whole):
//   <stem>.csv            mean curve with standard deviation
//   <stem>.h5 / .xdmf     curves (mean and per specimen), config, seeds, version, run summaries, and the final
//                         state of every specimen (positions, bond status, residual bond strain) for ParaView
//   <stem>.png            the curve, with the measured one when given (needs /usr/bin/python3 + matplotlib)
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "experiments/run_result.hpp"
#include "experiments/curve.hpp"
#include "io/atomic_file.hpp"

namespace aerobpm {

struct RunRecord {
  std::string kind;         // "compression", "bending", ...
  std::string config_text;  // the TOML the run was configured with
  std::vector<std::uint64_t> seeds;
  std::vector<std::vector<std::pair<std::string, double>>> summaries;  // per specimen, name -> value
};

struct ResultPaths {
  std::string csv, h5, xdmf, png;
};

// Stages the CSV, HDF5 and XDMF files into set (committed by the caller, with its other files).
ResultPaths write_results(OutputSet& set, const std::string& dir, const std::string& stem, const Curve& mean,
                          const std::vector<Curve>& per_specimen, const std::vector<FinalState>& states,
                          const RunRecord& record, const CurveColumns& columns = {});
// The same as a set of their own, committed.
ResultPaths write_results(const std::string& dir, const std::string& stem, const Curve& mean,
                          const std::vector<Curve>& per_specimen, const std::vector<FinalState>& states,
                          const RunRecord& record, const CurveColumns& columns = {});

// The same for the runs of an ensemble (anything with a curve, a summary and a final state): their curves, final
// states and summaries under record.
template <class Run>
ResultPaths write_results(OutputSet& set, const std::string& dir, const std::string& stem, const Curve& mean,
                          const std::vector<Run>& runs, RunRecord record, const CurveColumns& columns = {}) {
  std::vector<Curve> curves;
  std::vector<FinalState> states;
  for (const Run& r : runs) {
    curves.push_back(r.curve);
    states.push_back(r.final_state);
    record.summaries.push_back(summary_fields(r.summary));
  }
  return write_results(set, dir, stem, mean, curves, states, record, columns);
}
template <class Run>
ResultPaths write_results(const std::string& dir, const std::string& stem, const Curve& mean,
                          const std::vector<Run>& runs, RunRecord record, const CurveColumns& columns = {}) {
  OutputSet set;
  const ResultPaths paths = write_results(set, dir, stem, mean, runs, std::move(record), columns);
  set.commit();
  return paths;
}

// The final state of specimen k of a result file (write_results), checked: shapes, bond ends, finite positions,
// positive radii. bond_length0 and bond_radius stay empty for files written before they were stored. Errors name
// the file and the dataset (and the specimens the file holds).
FinalState read_final_state(const std::string& path, std::size_t k);

// Plots CSV curves (label, path) into png with scripts/plot_curves.py; returns false (and logs why) when Python
// or matplotlib is missing, so that a missing plot never fails a run.
bool plot_curves(const std::string& png, const std::vector<std::pair<std::string, std::string>>& series,
                 const std::string& title, const std::vector<std::string>& extra_args = {});
// The same as a file of set, from the series' staged files (a figure that cannot be made removes the previous one
// at commit: OutputSet::external).
bool plot_curves(OutputSet& set, const std::string& png, const std::vector<std::pair<std::string, std::string>>& series,
                 const std::string& title, const std::vector<std::string>& extra_args = {});

}  // namespace aerobpm
