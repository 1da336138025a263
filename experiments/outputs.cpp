#include "experiments/outputs.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numeric>

#include "experiments/subprocess.hpp"
#include "io/atomic_file.hpp"
#include "io/hdf5_file.hpp"
#include "io/xdmf.hpp"
#include "io/input_error.hpp"

namespace aerobpm {

namespace {
void write_branch(h5::File& f, const std::string& group, const CurveBranch& b) {
  f.write(group + "/x", std::span<const double>(b.strain));
  f.write(group + "/y", std::span<const double>(b.stress));
  f.write(group + "/y_std", std::span<const double>(b.stress_std));
}

void write_curve(h5::File& f, const std::string& group, const Curve& c, const CurveColumns& col) {
  write_branch(f, group + "/load", c.load);
  write_branch(f, group + "/unload", c.unload);
  f.set_attribute(group, "x", col.x + " (SI in the file)");
  f.set_attribute(group, "y", col.y + " (SI in the file)");
}

xdmf::Grid particle_grid(const std::string& g, std::size_t n) {
  xdmf::Grid grid;
  grid.name = g + " particles";
  grid.topology = xdmf::Topology::points;
  grid.points = n;
  grid.geometry = g + "/position";
  grid.connectivity = g + "/vertex_index";  // without it the point grid has no cells (and no readable topology)
  grid.fields = {{"radius", g + "/radius", 1, xdmf::Number::float64}};
  return grid;
}

xdmf::Grid bond_grid(const std::string& g, std::size_t n, std::size_t bonds) {
  xdmf::Grid grid;
  grid.name = g + " bonds";
  grid.topology = xdmf::Topology::lines;
  grid.points = n;
  grid.geometry = g + "/position";
  grid.lines = bonds;
  grid.connectivity = g + "/bond_particles";
  grid.fields = {{"status (0 intact, 1 collapsed, 2 broken)", g + "/bond_status", 1, xdmf::Number::uint8},
                 {"residual strain", g + "/bond_strain", 1, xdmf::Number::float64}};
  return grid;
}

void write_state(h5::File& f, const std::string& g, const FinalState& s) {
  f.write(g + "/position", std::span<const Vec3>(s.position));
  f.write(g + "/radius", std::span<const double>(s.radius));
  std::vector<std::uint32_t> vertex(s.position.size());
  std::iota(vertex.begin(), vertex.end(), 0u);
  f.write(g + "/vertex_index", std::span<const std::uint32_t>(vertex));
  std::vector<std::uint32_t> pairs(2 * s.bond_first.size());
  for (std::size_t q = 0; q < s.bond_first.size(); ++q) pairs[2 * q] = s.bond_first[q], pairs[2 * q + 1] = s.bond_second[q];
  f.write(g + "/bond_particles", std::span<const std::uint32_t>(pairs), 2);
  f.write(g + "/bond_status", std::span<const std::uint8_t>(s.bond_status));
  f.write(g + "/bond_strain", std::span<const double>(s.bond_strain));
  // The bonds' L0 and radius let `aerobpm export` write the final state as a specimen (run_result.hpp).
  if (s.bond_length0.size() == s.bond_first.size() && s.bond_radius.size() == s.bond_first.size()) {
    f.write(g + "/bond_length0", std::span<const double>(s.bond_length0));
    f.write(g + "/bond_radius", std::span<const double>(s.bond_radius));
  }
}
}  // namespace

ResultPaths write_results(const std::string& dir, const std::string& stem, const Curve& mean,
                          const std::vector<Curve>& per_specimen, const std::vector<FinalState>& states,
                          const RunRecord& record, const CurveColumns& columns) {
  OutputSet set;
  const ResultPaths paths = write_results(set, dir, stem, mean, per_specimen, states, record, columns);
  set.commit();
  return paths;
}

ResultPaths write_results(OutputSet& set, const std::string& dir, const std::string& stem, const Curve& mean,
                          const std::vector<Curve>& per_specimen, const std::vector<FinalState>& states,
                          const RunRecord& record, const CurveColumns& columns) {
  std::filesystem::create_directories(dir);
  ResultPaths paths;
  const std::string base = (std::filesystem::path(dir) / stem).string();
  paths.csv = base + ".csv", paths.h5 = base + ".h5", paths.xdmf = base + ".xdmf", paths.png = base + ".png";

  std::vector<std::string> header = {fmt::format("aerobpm {} {} result: mean over {} specimen(s) (seeds:{})",
                                                 AEROBPM_VERSION, record.kind, per_specimen.size(), [&] {
                                                   std::string s;
                                                   for (auto v : record.seeds) s += fmt::format(" {}", v);
                                                   return s;
                                                 }())};
  set.write(paths.csv, curve_csv(mean, header, columns));

  std::vector<xdmf::Grid> grids;
  {
    h5::File f = h5::File::create(paths.h5);
    f.set_attribute("/", "format", std::string("aerobpm-result"));
    f.set_attribute("/", "kind", record.kind);
    f.set_attribute("/", "aerobpm_version", std::string(AEROBPM_VERSION));
    f.write_string("/config", record.config_text);
    std::vector<double> seeds(record.seeds.begin(), record.seeds.end());
    f.write("/seeds", std::span<const double>(seeds));
    write_curve(f, "/curve/mean", mean, columns);
    for (std::size_t k = 0; k < per_specimen.size(); ++k) {
      const std::string g = fmt::format("/curve/specimen_{}", k);
      write_curve(f, g, per_specimen[k], columns);
      if (k < record.summaries.size())
        for (const auto& [name, value] : record.summaries[k]) f.set_attribute(g, name, value);
    }
    for (std::size_t k = 0; k < states.size(); ++k) {
      const std::string g = fmt::format("/final_state/specimen_{}", k);
      write_state(f, g, states[k]);
      grids.push_back(particle_grid(g, states[k].position.size()));
      grids.push_back(bond_grid(g, states[k].position.size(), states[k].bond_first.size()));
    }
    f.close(set);
  }
  xdmf::write(set, paths.xdmf, std::filesystem::path(paths.h5).filename().string(), grids);
  return paths;
}

FinalState read_final_state(const std::string& path, std::size_t k) {
  const h5::File f = h5::File::open(path);
  if (!f.has_attribute("/", "format") || f.string_attribute("/", "format") != "aerobpm-result")
    throw InputFileError(fmt::format("{}: not an aerobpm result (attribute format is not \"aerobpm-result\")", path));
  const std::string g = fmt::format("/final_state/specimen_{}", k);
  if (!f.exists(g + "/position")) {
    std::size_t n = 0;
    while (f.exists(fmt::format("/final_state/specimen_{}/position", n))) ++n;
    throw InputFileError(fmt::format("{}: {} does not exist; the file holds the final states of {} specimen(s), "
                                         "0 to {}",
                                         path, g, n, n == 0 ? 0 : n - 1));
  }
  FinalState s;
  s.position = f.read_vec3(g + "/position");
  const std::size_t n = s.position.size();
  s.radius = f.read<double>(g + "/radius", n);
  const std::vector<std::uint32_t> ends = f.read<std::uint32_t>(g + "/bond_particles", {}, 2);
  const std::size_t nb = ends.size() / 2;
  for (std::size_t q = 0; q < nb; ++q) {
    if (ends[2 * q] >= ends[2 * q + 1] || ends[2 * q + 1] >= n)
      throw InputFileError(fmt::format("{}: {}/bond_particles: bond {} joins particles {} and {}; need first < "
                                           "second < {} (the particle count)",
                                           path, g, q, ends[2 * q], ends[2 * q + 1], n));
    s.bond_first.push_back(ends[2 * q]), s.bond_second.push_back(ends[2 * q + 1]);
  }
  s.bond_status = f.read<std::uint8_t>(g + "/bond_status", nb);
  s.bond_strain = f.read<double>(g + "/bond_strain", nb);
  if (f.exists(g + "/bond_length0")) s.bond_length0 = f.read<double>(g + "/bond_length0", nb);
  if (f.exists(g + "/bond_radius")) s.bond_radius = f.read<double>(g + "/bond_radius", nb);
  for (std::size_t i = 0; i < n; ++i)
    if (!s.position[i].allFinite() || !(s.radius[i] > 0.0))
      throw InputFileError(fmt::format("{}: {}: particle {} has a non-finite position or a radius <= 0", path, g, i));
  return s;
}

namespace {
bool plot(const std::string& png, const std::vector<std::pair<std::string, std::string>>& series,
          const std::string& title, const std::vector<std::string>& extra_args, const OutputSet* set) {
  std::vector<std::string> args = {png};
  for (const auto& [label, path] : series) args.push_back(label + "=" + (set ? set->staged(path) : path));
  args.insert(args.end(), {"--title", title});
  args.insert(args.end(), extra_args.begin(), extra_args.end());
  return run_python_script("plot_curves.py", args);
}
}  // namespace

bool plot_curves(const std::string& png, const std::vector<std::pair<std::string, std::string>>& series,
                 const std::string& title, const std::vector<std::string>& extra_args) {
  return plot(png, series, title, extra_args, nullptr);
}

bool plot_curves(OutputSet& set, const std::string& png, const std::vector<std::pair<std::string, std::string>>& series,
                 const std::string& title, const std::vector<std::string>& extra_args) {
  return plot(set.external(png), series, title, extra_args, &set);
}

}  // namespace aerobpm
