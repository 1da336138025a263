#pragma once
// `aerobpm export`: a specimen file (generate, import) or the final state of one specimen of a result file
// (compress, bend) as the CSV files and / or the LAMMPS data file of docs/import_export.md.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "specimen/specimen_export.hpp"

namespace aerobpm {

struct ExportJob {
  std::string input;                    // specimen.h5 or a result's .h5 (told apart by its format attribute)
  // Which final state of a result file, counted from 1 as the run's log counts its specimens (K is the group
  // /final_state/specimen_{K-1}); none: the first. Not for a specimen file.
  std::optional<std::int64_t> specimen;
  std::string particles_csv, bonds_csv;  // both or neither
  std::string lammps_data;               // optional
  ExportOptions options;
};

struct ExportJobResult {
  std::string source;  // "specimen" or "final state k of compression" ...
  std::size_t particles = 0, bonds = 0, broken_left_out = 0;
  std::vector<std::string> written, warnings;
};

// Checks the outputs first (their folders; no path given twice or equal to the input), reads the input, writes
// the requested files as one set (all replaced, or none). Throws std::runtime_error naming the file (and the
// dataset or option) when something is wrong.
ExportJobResult run_export_job(const ExportJob& job);

}  // namespace aerobpm
