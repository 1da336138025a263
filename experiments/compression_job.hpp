#pragma once
// `aerobpm compress`: a compression config read whole, its specimens run and averaged, the results written.
#include <optional>
#include <string>

#include "experiments/compression.hpp"
#include "experiments/experiment_config.hpp"
#include "experiments/outputs.hpp"

namespace aerobpm {

struct CompressionJob {
  ExperimentConfig config;
  CompressionSpec spec;
  std::string speed_option;  // "--speed" when the punch speed came from that option
};

// Reads every table of the config (unknown keys are refused); punch_speed_mm_s, when given, replaces
// [compression] punch_speed_mm_s and is checked against the same range.
CompressionJob read_compression_job(const std::string& path, const ExperimentOverrides& overrides = {},
                                    std::optional<double> punch_speed_mm_s = std::nullopt);
// The same for the common tables already read (read_experiment_config).
CompressionJob read_compression_job(ExperimentConfig config, std::optional<double> punch_speed_mm_s = std::nullopt);

struct CompressionJobResult {
  EnsembleRun run;
  ResultPaths paths;
};

// Makes the specimens, runs them (progress on stderr), writes <output>/compression.{csv,h5,xdmf,png}. The
// specimens are spread over the ranks; the root alone locks the folder and writes (its paths are empty on the
// others).
CompressionJobResult run_compression_job(const CompressionJob& job, const Ranks& ranks = Ranks::single());

}  // namespace aerobpm
