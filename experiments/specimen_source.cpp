#include "experiments/specimen_source.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>

#include "specimen/generator.hpp"
#include "specimen/specimen_config.hpp"
#include "specimen/specimen_io.hpp"

namespace aerobpm {

std::string folder_of(const std::string& path) {
  const auto parent = std::filesystem::path(path).parent_path();
  return parent.empty() ? "." : parent.string();
}

std::string resolve_path(const std::string& base_dir, const std::string& path) {
  const std::filesystem::path p(path);
  return p.is_absolute() ? p.string() : (std::filesystem::path(base_dir) / p).lexically_normal().string();
}

SpecimenSource read_specimen_source(const ConfigTable& root, const std::string& base_dir) {
  const ConfigTable t = root.table("specimen");
  SpecimenSource s;
  if (t.has("files")) {
    if (t.has("config") || t.has("seeds")) t.fail("files", "give either files or config + seeds, not both");
    for (const auto& f : t.strings("files")) s.files.push_back(resolve_path(base_dir, f));
    if (s.files.empty()) t.fail("files", "the list is empty");
    return s;
  }
  s.config_path = resolve_path(base_dir, t.string("config"));
  if (!std::filesystem::exists(s.config_path))
    t.fail("config", fmt::format("specimen config '{}' does not exist", s.config_path));
  s.spec = load_generator_spec(s.config_path, &s.config_text);
  for (double v : t.numbers("seeds")) {
    if (v < 0 || v != static_cast<double>(static_cast<std::uint64_t>(v)))
      t.fail("seeds", fmt::format("{} is not a non-negative integer seed", v));
    if (std::find(s.seeds.begin(), s.seeds.end(), static_cast<std::uint64_t>(v)) != s.seeds.end())
      t.fail("seeds", fmt::format("seed {} is listed twice: the mean would count that specimen twice", v));
    s.seeds.push_back(static_cast<std::uint64_t>(v));
  }
  if (s.seeds.empty()) t.fail("seeds", "the list is empty: give at least one seed");
  return s;
}

std::vector<Specimen> make_specimens(const SpecimenSource& source, Progress& progress) {
  std::vector<Specimen> out;
  if (!source.files.empty()) {
    for (const auto& f : source.files) out.push_back(load_specimen(f));
    return out;
  }
  out.resize(source.seeds.size());
  for (std::size_t k = 0; k < source.seeds.size(); ++k) {
    GeneratorSpec spec = source.spec;
    spec.seed = source.seeds[k];
    out[k] = generate(spec);
    out[k].config_text = source.config_text;
    progress.update(0, double(k + 1) / source.seeds.size(), fmt::format("specimen {} generated", k + 1));
  }
  return out;
}

}  // namespace aerobpm
