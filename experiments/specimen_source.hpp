#pragma once
// Where an experiment's specimens come from: a generator config and a list of seeds (one specimen per seed,
// generated once per run), or specimen files written by `aerobpm generate`.
//   [specimen]
//   config = "../specimens/cg_5k.toml"   # relative to the config file that names it
//   seeds = [1, 2, 3, 4, 5]
//   # or: files = ["a.h5", "b.h5"]
#include <cstdint>
#include <string>
#include <vector>

#include "experiments/progress.hpp"
#include "io/config.hpp"
#include "specimen/specimen.hpp"

namespace aerobpm {

struct SpecimenSource {
  GeneratorSpec spec;          // from `config`
  std::string config_path;     // resolved
  std::string config_text;
  std::vector<std::uint64_t> seeds;
  std::vector<std::string> files;  // instead of config + seeds
};

// `base_dir` is the folder of the config file (relative paths are resolved against it).
SpecimenSource read_specimen_source(const ConfigTable& root, const std::string& base_dir);
// Generates (or loads) every specimen, one after the other (the generator itself uses all threads).
std::vector<Specimen> make_specimens(const SpecimenSource& source, Progress& progress = Progress::silent());

// Folder of a file path ("." for a bare name), and a path resolved against a folder.
std::string folder_of(const std::string& path);
std::string resolve_path(const std::string& base_dir, const std::string& path);

}  // namespace aerobpm
