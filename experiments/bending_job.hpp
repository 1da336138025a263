#pragma once
// `aerobpm bend`: a bending config read whole, its specimens run and averaged, the results written.
#include <string>

#include "experiments/bending.hpp"
#include "experiments/experiment_config.hpp"
#include "experiments/outputs.hpp"

namespace aerobpm {

struct BendingJob {
  ExperimentConfig config;
  BendingSpec spec;
};

BendingJob read_bending_job(const std::string& path, const ExperimentOverrides& overrides = {});
BendingJob read_bending_job(ExperimentConfig config);  // the common tables already read (read_experiment_config)

struct BendingJobResult {
  BendingEnsemble run;
  ResultPaths paths;
  std::string supports_csv;  // path of supports.csv
};

// Makes the specimens, runs them, writes <output>/bending.{csv,h5,xdmf,png} and supports.csv. The specimens
// are spread over the ranks; the root alone locks the folder and writes.
BendingJobResult run_bending_job(const BendingJob& job, const Ranks& ranks = Ranks::single());

// supports.csv: the mean over the specimens of the punch force, the upward force on each support and the
// number of broken bonds, against the punch displacement (over the displacements every run reached).
std::string support_forces_csv(const BendingEnsemble& e);

}  // namespace aerobpm
