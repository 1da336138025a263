// `aerobpm export` of a specimen file and of a result's final state: the files written, broken bonds left out,
// L0 and radius kept, and the import of the export equal to what was exported.
#include <catch2/catch.hpp>

#include <filesystem>

#include "experiments/export_job.hpp"
#include "experiments/outputs.hpp"
#include "specimen/specimen_import.hpp"
#include "specimen/specimen_io.hpp"
#include "tests/scratch.hpp"

using namespace aerobpm;
using aerobpm::testing::scratch;
namespace fs = std::filesystem;

namespace {
const std::string kConfig = std::string(AEROBPM_SOURCE_DIR) + "/configs/specimens/cg_300.toml";

FinalState three_in_a_row() {
  FinalState s;
  s.position = {Vec3(0, 0, 0.005), Vec3(1e-3, 0, 0.005), Vec3(2.1e-3, 0, 0.005)};
  s.radius = {4e-4, 4e-4, 4e-4};
  s.bond_first = {0, 0, 1};
  s.bond_second = {1, 2, 2};
  s.bond_status = {1, 2, 0};  // collapsed, broken, intact
  s.bond_strain = {-0.1, 0.5, 0.01};
  s.bond_length0 = {1.1e-3, 1.4e-3, 1.09e-3};
  s.bond_radius = {2e-4, 2.5e-4, 3e-4};
  return s;
}
}  // namespace

TEST_CASE("export: a result's final state as CSV and LAMMPS; broken bonds left out, L0 and radius kept", "[export]") {
  const fs::path d = scratch("export_final_state");
  Curve c;
  c.load.strain = {0.0, 0.1};
  c.load.stress = {0.0, 1.0};
  c.load.stress_std = {0.0, 0.0};
  const std::string config = "[model]\nparticle_density_kg_m3 = 123.0\n";
  FinalState other = three_in_a_row();
  other.position[2].x() = 2.2e-3;
  const ResultPaths paths =
      write_results(d.string(), "compression", c, {c, c}, {three_in_a_row(), other}, {"compression", config, {1, 2}, {}});
  const FinalState back = read_final_state(paths.h5, 1);
  CHECK(back.position[2].x() == 2.2e-3);
  CHECK(back.bond_length0 == three_in_a_row().bond_length0);
  CHECK_THROWS_WITH(read_final_state(paths.h5, 2), Catch::Contains("specimen_2") && Catch::Contains("0 to 1"));

  ExportJob job;
  job.input = paths.h5;
  job.particles_csv = (d / "p.csv").string();
  job.bonds_csv = (d / "b.csv").string();
  job.lammps_data = (d / "s.data").string();
  const ExportJobResult r = run_export_job(job);
  CHECK(r.particles == 3);
  CHECK(r.bonds == 2);
  CHECK(r.broken_left_out == 1);
  CHECK(r.written.size() == 3);
  const std::string bonds = testing::read(d / "b.csv");
  CHECK_THAT(bonds, Catch::Contains("id1,id2,radius,length0\n1,2,0.00020000000000000001,0.0011000000000000001\n"
                                    "2,3,0.00029999999999999997,0.00109\n"));
  CHECK_THAT(testing::read(d / "s.data"),
             Catch::Contains("Atoms # bpm/sphere\n\n1 1 1 0.00080000000000000004 123 0 0 0.0050000000000000001\n"));

  const Specimen s = import_csv_specimen(job.particles_csv, job.bonds_csv, kConfig, {}).specimen;
  CHECK(s.particles.position[2] == three_in_a_row().position[2]);
  CHECK(s.bonds.length0[1] == 1.09e-3);
  CHECK(s.bonds.radius[0] == 2e-4);

  // A specimen file exports the same way; an unknown input or a missing output folder is refused up front.
  save_specimen((d / "s.h5").string(), s);
  ExportJob again = job;
  again.input = (d / "s.h5").string();
  again.lammps_data.clear();
  again.particles_csv = (d / "p2.csv").string();
  again.bonds_csv = (d / "b2.csv").string();
  CHECK(run_export_job(again).source == "specimen");
  CHECK(testing::read(d / "b2.csv").substr(testing::read(d / "b2.csv").find('\n')) ==
        bonds.substr(bonds.find('\n')));
  again.lammps_data = (d / "no_such_folder" / "x.data").string();
  CHECK_THROWS_WITH(run_export_job(again), Catch::Contains("no_such_folder") && Catch::Contains("does not exist"));
  again.lammps_data.clear();
  again.specimen = 1;
  CHECK_THROWS_WITH(run_export_job(again), Catch::Contains("--specimen 1") && Catch::Contains("a specimen file"));
  // A result's specimens count from 1, as the run's log counts them; outputs at one path are refused.
  job.specimen = 2;
  job.lammps_data.clear();
  CHECK(run_export_job(job).particles == 3);
  CHECK_THAT(testing::read(d / "p.csv"), Catch::Contains("final state of specimen 2") && Catch::Contains("0.0022000000000000001"));
  for (std::int64_t k : {0, 3, -1}) {
    job.specimen = k;
    CHECK_THROWS_WITH(run_export_job(job), Catch::Contains(fmt::format("--specimen {}:", k)) &&
                                               Catch::Contains("holds the final states of 2 specimen(s); give 1 to 2"));
  }
  job.specimen.reset();
  job.bonds_csv = job.particles_csv;
  CHECK_THROWS_WITH(run_export_job(job), Catch::Contains("--csv (particles) and --csv (bonds) name the same file"));
  fs::remove_all(d);
}
