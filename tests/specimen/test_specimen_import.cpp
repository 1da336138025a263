// Import and export of specimens (docs/import_export.md): CSV and LAMMPS layouts, the exact round trip, every
// error naming its file and line, and the SHA-256 of the provenance.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>

#include "io/sha256.hpp"
#include "specimen/generator.hpp"
#include "specimen/specimen_config.hpp"
#include "specimen/specimen_export.hpp"
#include "specimen/specimen_import.hpp"
#include "specimen/specimen_io.hpp"
#include "tests/scratch.hpp"

using namespace aerobpm;
using aerobpm::testing::scratch;
namespace fs = std::filesystem;

namespace {
const std::string kConfig = std::string(AEROBPM_SOURCE_DIR) + "/configs/specimens/cg_300.toml";

const Specimen& generated() {
  static const Specimen s = [] {
    GeneratorSpec spec = load_generator_spec(kConfig);
    spec.seed = 1;
    return generate(spec);
  }();
  return s;
}

// Bit for bit: positions, radii, bond ends, lengths and radii, and the material.
void check_same_structure(const Specimen& a, const Specimen& b) {
  REQUIRE(a.particles.size() == b.particles.size());
  REQUIRE(a.bonds.size() == b.bonds.size());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < a.particles.size(); ++i)
    differ += a.particles.position[i] != b.particles.position[i] || a.particles.radius[i] != b.particles.radius[i] ||
              a.particles.mass[i] != b.particles.mass[i] || a.particles.youngs_modulus[i] != b.particles.youngs_modulus[i];
  for (std::size_t q = 0; q < a.bonds.size(); ++q)
    differ += a.bonds.first[q] != b.bonds.first[q] || a.bonds.second[q] != b.bonds.second[q] ||
              a.bonds.length0[q] != b.bonds.length0[q] || a.bonds.radius[q] != b.bonds.radius[q] ||
              a.bonds.youngs_modulus[q] != b.bonds.youngs_modulus[q] || a.bonds.poisson[q] != b.bonds.poisson[q];
  CHECK(differ == 0);
}

ImportResult import_csv_text(const fs::path& dir, const std::string& particles, const std::string& bonds,
                             ImportOptions o = {}) {
  testing::write(dir / "p.csv", particles);
  if (!bonds.empty()) testing::write(dir / "b.csv", bonds);
  return import_csv_specimen((dir / "p.csv").string(), bonds.empty() ? "" : (dir / "b.csv").string(), kConfig, o);
}

ImportResult import_lammps_text(const fs::path& dir, const std::string& text, ImportOptions o = {}) {
  testing::write(dir / "d.data", text);
  return import_lammps_specimen((dir / "d.data").string(), kConfig, o);
}

// Three particles 1 mm apart on x, radius 0.4 mm, bonded in a chain.
const std::string kParticles = "# three in a row\nid,x,y,z,radius\n10,0,0,0.005,4e-4\n20,1e-3,0,0.005,4e-4\n"
                               "30,2e-3,0,0.005,4e-4\n";
const std::string kBonds = "id1,id2\n10,20\n30,20\n";
}  // namespace

TEST_CASE("SHA-256 of the standard test vectors and of a file", "[import]") {
  CHECK(sha256_hex("") == "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  CHECK(sha256_hex("abc") == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  CHECK(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq") ==
        "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  CHECK(sha256_hex(std::string(1000000, 'a')) == "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  const fs::path d = scratch("sha256");
  testing::write(d / "f", std::string(200000, 'x') + "tail");
  CHECK(sha256_file((d / "f").string()) == sha256_hex(std::string(200000, 'x') + "tail"));
  CHECK_THROWS_WITH(sha256_file((d / "missing").string()), Catch::Contains("missing"));
  fs::remove_all(d);
}

TEST_CASE("CSV: ids sorted, bonds first < second, L0 and radius as the generator computes them", "[import]") {
  const fs::path d = scratch("import_csv");
  const ImportResult r = import_csv_text(d, kParticles, kBonds);
  const Specimen& s = r.specimen;
  REQUIRE(s.particles.size() == 3);
  CHECK(s.particles.position[1] == Vec3(1e-3, 0, 0.005));
  CHECK(s.particles.radius[2] == 4e-4);
  const GeneratorSpec config = load_generator_spec(kConfig);
  CHECK(s.particles.mass[0] == config.material.particle_density * 4.0 / 3.0 * std::numbers::pi * 4e-4 * 4e-4 * 4e-4);
  REQUIRE(s.bonds.size() == 2);
  CHECK(s.bonds.first[0] == 0);
  CHECK(s.bonds.second[0] == 1);
  CHECK(s.bonds.first[1] == 1);  // 30-20 became (1, 2)
  CHECK(s.bonds.second[1] == 2);
  CHECK(s.bonds.length0[1] == (Vec3(2e-3, 0, 0.005) - Vec3(1e-3, 0, 0.005)).norm());
  CHECK(s.bonds.radius[0] == std::min(config.bond_radius, 4e-4));
  CHECK(s.bonds.youngs_modulus[0] == config.material.bond_youngs);
  CHECK(s.stats.bonds_per_particle == Approx(4.0 / 3.0));
  CHECK(s.stats.min_gap == Approx(2e-4));
  CHECK(s.stats.max_residual_overlap == 0.0);
  CHECK(s.spec.particle_radius == Approx(4e-4).epsilon(1e-15));
  REQUIRE(s.provenance.sources.size() == 2);
  CHECK(s.provenance.format == "csv");
  CHECK(s.provenance.sources[0].sha256 == sha256_file((d / "p.csv").string()));
  CHECK(s.provenance.sources[1].role == "bonds");
  CHECK(s.provenance.sources[1].sha256 == sha256_file((d / "b.csv").string()));
  // Given radius and length0 columns win; units scale every length.
  ImportOptions um;
  um.length_unit = 1e-6;
  const ImportResult g = import_csv_text(
      d, "id,radius,x,y,z\n1,400,0,0,5000\n2,400,1000,0,5000\n", "id2,id1,length0,radius\n2,1,990,150\n", um);
  CHECK(g.specimen.particles.position[1].x() == 1000 * 1e-6);
  CHECK(g.specimen.bonds.length0[0] == 990 * 1e-6);
  CHECK(g.specimen.bonds.radius[0] == 150 * 1e-6);
  // Length columns may name their unit (MUSEN's and LIGGGHTS's exports do), which wins over the length unit; L0
  // stands for length0, names are read regardless of case.
  const ImportResult named = import_csv_text(d, "ID,X_mm,y_mm,z_m,radius_um\n1,0,0,0.005,400\n2,1,0,0.005,400\n",
                                             "id1,id2,L0_m,radius_m\n1,2,0.00099,1.5e-4\n", um);
  CHECK(named.specimen.particles.position[1] == Vec3(1e-3, 0, 0.005));
  CHECK(named.specimen.particles.radius[0] == 400 * 1e-6);
  CHECK(named.specimen.bonds.length0[0] == 0.00099);
  CHECK(named.specimen.bonds.radius[0] == 1.5e-4);
  CHECK_THROWS_WITH(import_csv_text(d, "id,x_in,y,z,radius\n1,0,0,0,1\n", "id1,id2\n1,2\n"),
                    Catch::Contains("p.csv:1: unknown column 'x_in'") && Catch::Contains("x_m, x_mm, x_um"));
  CHECK_THROWS_WITH(import_csv_text(d, "id,x,x_mm,y,z,radius\n1,0,0,0,0,1\n", "id1,id2\n1,2\n"),
                    Catch::Contains("p.csv:1: column 'x_mm' appears twice in the header (also as 'x')"));
  // The particles stick out of cg_300's cylinder (12.2 mm wide, centred on the origin)? x up to 2.4 mm: no.
  CHECK(r.warnings.empty());
  // Saved and loaded: the provenance is kept.
  save_specimen((d / "s.h5").string(), s);
  const Specimen back = load_specimen((d / "s.h5").string());
  check_same_structure(s, back);
  CHECK(back.provenance.sources[1].sha256 == s.provenance.sources[1].sha256);
  CHECK(back.provenance.config_path == kConfig);
  CHECK(back.config_text == s.config_text);
  fs::remove_all(d);
}

TEST_CASE("export then import is exact: CSV and LAMMPS, bit for bit, and the export of the import is the same text",
          "[import][export]") {
  const fs::path d = scratch("roundtrip");
  const Specimen& g = generated();
  const ExportPacking e = export_packing(g, "cg_300 seed 1");
  const ExportOptions o;
  testing::write(d / "p.csv", particles_csv(e, o));
  testing::write(d / "b.csv", bonds_csv(e, o));
  const Specimen csv = import_csv_specimen((d / "p.csv").string(), (d / "b.csv").string(), kConfig, {}).specimen;
  check_same_structure(g, csv);
  CHECK(csv.stats.bonds_per_particle == g.stats.bonds_per_particle);
  CHECK(csv.stats.packing_fraction_final == g.stats.packing_fraction_final);
  CHECK(csv.stats.min_gap == g.stats.min_gap);
  CHECK(particles_csv(export_packing(csv, "cg_300 seed 1"), o) == particles_csv(e, o));
  CHECK(bonds_csv(export_packing(csv, "cg_300 seed 1"), o) == bonds_csv(e, o));

  for (const std::string& style : export_atom_styles()) {
    INFO(style);
    ExportOptions lo;
    lo.atom_style = style;
    testing::write(d / "d.data", lammps_data(e, lo));
    ImportOptions io;
    io.bonds_by_distance = style == "sphere";  // that style has no bonds: made again by the config's distance
    const ImportResult r = import_lammps_specimen((d / "d.data").string(), kConfig, io);
    check_same_structure(g, r.specimen);  // L0 and radius computed from the config, as the generator did
    CHECK(r.warnings.empty());            // the density written is the config's
  }
  // A length unit other than 1 rounds in the last bits.
  ExportOptions um;
  um.length_unit = 1e-6;
  testing::write(d / "p.csv", particles_csv(e, um));
  testing::write(d / "b.csv", bonds_csv(e, um));
  ImportOptions ium;
  ium.length_unit = 1e-6;
  const Specimen s_um = import_csv_specimen((d / "p.csv").string(), (d / "b.csv").string(), kConfig, ium).specimen;
  double worst = 0.0;
  for (std::size_t i = 0; i < g.particles.size(); ++i)
    worst = std::max(worst, (s_um.particles.position[i] - g.particles.position[i]).norm() / g.particles.radius[i]);
  CHECK(worst < 1e-14);  // a few ulps of a centimetre, of the radius
  fs::remove_all(d);
}

TEST_CASE("bonds by distance are the generator's bonds", "[import]") {
  const fs::path d = scratch("by_distance");
  const Specimen& g = generated();
  const ExportPacking e = export_packing(g, "cg_300 seed 1");
  testing::write(d / "p.csv", particles_csv(e, {}));
  ImportOptions o;
  o.bonds_by_distance = true;
  const Specimen s = import_csv_specimen((d / "p.csv").string(), "", kConfig, o).specimen;
  check_same_structure(g, s);
  CHECK(s.provenance.bonds_by_distance);
  CHECK_THROWS_WITH(import_csv_specimen((d / "p.csv").string(), "", kConfig, {}),
                    Catch::Contains("p.csv") && Catch::Contains("no bonds"));
  fs::remove_all(d);
}

TEST_CASE("CSV errors name the file, the line and the culprit", "[import]") {
  const fs::path d = scratch("import_errors");
  const auto fails = [&](const std::string& particles, const std::string& bonds, const std::string& where,
                         const std::string& what, ImportOptions o = {}) {
    INFO(particles << "\n--\n" << bonds);
    CHECK_THROWS_WITH(import_csv_text(d, particles, bonds, o), Catch::Contains(where) && Catch::Contains(what));
  };
  const std::string header = "id,x,y,z,radius\n";
  fails(header + "1,0,0,0,4e-4\n1,1e-3,0,0,4e-4\n", kBonds, "p.csv:3", "particle id 1 is also on line 2");
  fails(kParticles, "id1,id2\n10,40\n", "b.csv:2", "particle id 40");
  fails(kParticles, "id1,id2\n10,10\n", "b.csv:2", "to itself");
  fails(kParticles, "id1,id2\n10,20\n20,10\n", "b.csv:3", "duplicates the bond on line 2");
  fails(kParticles, "id1,id2\n10,20\n\n10,20\n", "b.csv:4", "duplicates the bond on line 2");
  fails(header + "1,0,0,0,4e-4\n2,7e-4,0,0,4e-4\n", "id1,id2\n1,2\n", "p.csv:2", "overlap by");
  fails(header + "1,0,0,0,4e-4\n2,0,0,nan,4e-4\n", kBonds, "p.csv:3", "z = nan is not finite");
  fails(header + "1,0,0,0,4e-4\n2,0,inf,0,4e-4\n", kBonds, "p.csv:3", "y = inf is not finite");
  fails(header + "1,0,0,0,0\n", kBonds, "p.csv:2", "radius = 0 must be > 0");
  fails(header + "1,0,0,0,-4e-4\n", kBonds, "p.csv:2", "radius = -4e-4 must be > 0");
  fails(header + "1,0,0,0,nan\n", kBonds, "p.csv:2", "radius = nan is not finite");
  fails(header + "1,0,0,0\n", kBonds, "p.csv:2", "4 fields, but the header names 5 columns");
  fails(header + "1,0,0,zero,4e-4\n", kBonds, "p.csv:2", "z 'zero' is not a number");
  fails(header + "1.5,0,0,0,4e-4\n", kBonds, "p.csv:2", "id '1.5' is not an integer");
  fails("id,x,y,radius\n", kBonds, "p.csv:1", "lacks column 'z'");
  fails("id,x,y,z,radius,colour\n", kBonds, "p.csv:1", "unknown column 'colour'");
  fails("# only a comment\n", kBonds, "p.csv", "no header line");
  fails(kParticles, "id1,id2,length0\n10,20,0\n", "b.csv:2", "length0 = 0 must be > 0");
  fails(kParticles, "id1,id2,length0\n10,20,-1e-3\n", "b.csv:2", "must be > 0");
  fails(kParticles, "id1,id2,radius\n10,20,1e-3\n10,x,1e-3\n", "b.csv:3", "id2 'x' is not an integer");
  // Lengths beyond any packing, whose volumes, masses or distances would overflow or vanish.
  fails(header + "1,0,0,0,2e3\n", kBonds, "p.csv:2", "radius = 2e3 is 2000 m with --length-unit 1, outside the plausible range [1e-08, 1] m");
  fails(header + "1,0,0,5e9,4e-4\n", kBonds, "p.csv:2", "z = 5e9 is 5e+09 m with --length-unit 1, outside the plausible range [-10, 10] m");
  fails(header + "1,-1e300,0,0,1e-3\n", kBonds, "p.csv:2", "x = -1e300 is -1e+300 m with --length-unit 1, outside");
  ImportOptions um;
  um.length_unit = 1e-6;
  fails(header + "1,0,0,0,1e-7\n", kBonds, "p.csv:2", "radius = 1e-7 is 1e-13 m with --length-unit 1e-06, outside the "
        "plausible range [1e-08, 1] m", um);
  fails(kParticles, "id1,id2,radius\n10,20,1e4\n", "b.csv:2", "radius = 1e4 is 10000 m with --length-unit 1, outside");
  fails(kParticles, "id1,id2,length0\n10,20,1e-300\n", "b.csv:2", "length0 1e-300 m is 1e-297 times their centre distance 0.001 m");
  // Within the tolerance an overlap is accepted and recorded.
  ImportOptions loose;
  loose.overlap_tolerance = 0.3;
  const ImportResult r = import_csv_text(d, header + "1,0,0,0.005,4e-4\n2,7e-4,0,0.005,4e-4\n", "id1,id2\n1,2\n", loose);
  CHECK(r.specimen.stats.max_residual_overlap == Approx(0.25).epsilon(1e-12) );
  fs::remove_all(d);
}

TEST_CASE("an overlap is found among many particles in linear time, and named with both lines", "[import]") {
  const fs::path d = scratch("overlap_many");
  // A 40 x 40 x 10 lattice of 16,000 spheres with gaps; one pair pushed together.
  std::string p = "id,x,y,z,radius\n", b = "id1,id2\n";
  int id = 1;
  for (int k = 0; k < 10; ++k)
    for (int j = 0; j < 40; ++j)
      for (int i = 0; i < 40; ++i, ++id) {
        const double x = i * 1e-3 + (id == 8002 ? -3e-4 : 0.0);  // 1e-4 into its neighbour 8001
        p += fmt::format("{},{:.17g},{:.17g},{:.17g},4e-4\n", id, x - 0.02, j * 1e-3 - 0.02, k * 1e-3);
        if (i > 0) b += fmt::format("{},{}\n", id - 1, id);
      }
  CHECK_THROWS_WITH(import_csv_text(d, p, b), Catch::Contains("p.csv:8002") && Catch::Contains("id 8001 (line 8002)") &&
                                                  Catch::Contains("id 8002 (line 8003)"));
  fs::remove_all(d);
}

TEST_CASE("LAMMPS: sphere, bpm/sphere and hybrid layouts, comments, skipped sections, image flags, units", "[import]") {
  const fs::path d = scratch("import_lammps");
  const std::string file = R"(LAMMPS data file written by a script (not aerobpm)

3 atoms   # comment
2 bonds
1 atom types
1 bond types
2 extra bond per atom
-5000 5000 xlo xhi
-5000 5000 ylo yhi
0 10000 zlo zhi

Masses

1 1.0

Atoms # hybrid bond sphere

3 1 2000 0 5000 7 800 147.0
1 1 0 0 5000 7 800 147.0 0 0 0
2 1 1000 0 -5000 7 800 147.0 0 0 1

Velocities

1 0 0 0 0 0 0
2 0 0 0 0 0 0
3 0 0 0 0 0 0

Bonds

1 1 1 2
2 1 3 2
)";
  ImportOptions um;
  um.length_unit = 1e-6;
  const ImportResult r = import_lammps_text(d, file, um);
  const Specimen& s = r.specimen;
  REQUIRE(s.particles.size() == 3);
  CHECK(s.particles.radius[0] == 0.5 * 800 * 1e-6);
  CHECK(s.particles.position[1].z() == Approx(5000 * 1e-6).epsilon(1e-15));  // image flag 1: -5000 + 10000 (the box)
  CHECK(s.particles.position[2].x() == 2000 * 1e-6);
  CHECK(s.bonds.size() == 2);
  CHECK(s.bonds.first[1] == 1);
  CHECK(s.bonds.second[1] == 2);
  CHECK(s.provenance.atom_style == "hybrid bond sphere");
  CHECK(s.provenance.sources[0].role == "lammps-data");
  CHECK(r.warnings.empty());  // 147 kg/m^3 is the config's density

  // bpm/sphere: id molecule type diameter density x y z; the density checked against the config.
  const std::string bpm = "title\n\n2 atoms\n1 bonds\n\nAtoms # bpm/sphere\n\n1 1 1 0.0008 1000 0 0 0.005\n"
                          "2 1 1 0.0008 1000 0.001 0 0.005\n\nBonds\n\n1 1 1 2\n";
  const ImportResult b = import_lammps_text(d, bpm);
  CHECK(b.specimen.particles.position[1].x() == 0.001);
  REQUIRE(b.warnings.size() == 1);
  CHECK_THAT(b.warnings[0], Catch::Contains("1000") && Catch::Contains("particle_density_kg_m3"));

  const auto fails = [&](const std::string& text, const std::string& where, const std::string& what,
                         ImportOptions o = {}) {
    INFO(text);
    CHECK_THROWS_WITH(import_lammps_text(d, text, o), Catch::Contains(where) && Catch::Contains(what));
  };
  fails("t\n\n2 atoms\n\nAtoms\n\n1 1 0.0008 1 0 0 0\n", "d.data:5", "does not name its atom style");
  fails("t\n\n2 atoms\n\nAtoms # atomic\n\n1 1 0 0 0\n", "d.data:5", "atom style 'atomic' has no diameter");
  fails("t\n\n2 atoms\n\nAtoms # hybrid\n\n1 1 0 0 0\n", "d.data:5", "--atom-style");
  fails("t\n\n2 atoms\n1 bonds\n\nAtoms # sphere\n\n1 1 0.0008 1 0 0 0\n2 1 0.0008 1 0.001 0\n", "d.data:9",
        "6 values; atom style 'sphere' has 7");
  fails("t\n\n2 atoms\n\nAtoms # sphere\n\n1 1 0.0008 1 0 0 0\n", "d.data:7", "the file ends after 1 of the 2");
  fails("t\n\n1 atoms\n\nAtoms # sphere\n\n1 1 0.0008 1 0 0 0\n2 1 0.0008 1 0.001 0 0\n", "d.data:8",
        "more entries than the header declares");
  fails("t\n\n1 atoms\n\nEllipsoids\n\n1 1\n", "d.data:5", "section 'Ellipsoids' is not read");
  fails("t\n\n1 atoms\n1 bonds\n\nAtoms # sphere\n\n1 1 0.0008 1 0 0 0\n", "d.data", "no Bonds section");
  fails("t\n\n1 atomz\n", "d.data:3", "unknown header line '1 atomz'");
  fails("t\n\n2 atoms\n1 bonds\n\nAtoms # sphere\n\n1 1 0.0008 1 0 0 0\n2 1 0 1 0.001 0 0\n\nBonds\n\n1 1 1 2\n",
        "d.data:9", "diameter = 0 must be > 0");
  fails("t\n\n2 atoms\n1 bonds\n\nAtoms # sphere\n\n1 1 0.0008 1 0 0 0\n2 1 0.0008 1 0.001 0 0\n\nBonds\n\n1 1 1 3\n",
        "d.data:13", "particle id 3");
  fails("t\n\n2 atoms\n1 bonds\n\nAtoms # sphere\n\n1 1 0.0008 1 0 0 0\n2 1 0.0008 1 0.001 0 0\n\nBonds\n\n1 1 2\n",
        "d.data:13", "a bond line has 4");
  fails("t\n\n1 atoms\n0 1 xlo xhi\n0 1 ylo yhi\n0 1 zlo zhi\n0.1 0 0 xy xz yz\n\nAtoms # sphere\n\n"
        "1 1 0.0008 1 0 0 0 1 0 0\n",
        "d.data:11", "triclinic");
  fails("t\n\n1 atoms\n0 1e6 xlo xhi\n0 1 ylo yhi\n0 1 zlo zhi\n\nAtoms # sphere\n\n1 1 0.0008 1 0 0 0 2 0 0\n",
        "d.data:10", "image flag 2 unwraps x to 2e+06 m, outside [-1e+06, 1e+06] m");
  fails("t\n\n1 atoms\n\nAtoms # sphere\n\n1 1 1e300 1 0 0 0\n", "d.data:7",
        "diameter = 1e300 is 1e+300 m with --length-unit 1, outside the plausible range [2e-08, 2] m");
  // Type counts are LAMMPS's ints: the PairIJ entries of the largest, N (N + 1) / 2, are counted without overflow.
  fails("t\n\n1 atoms\n9000000000 atom types\n\nPairIJ Coeffs\n\n1 1 1\n", "d.data:4",
        "atom types = 9000000000: LAMMPS allows at most 2147483647");
  fails("t\n\n1 atoms\n2147483647 atom types\n\nPairIJ Coeffs\n\n1 1 1\n", "d.data:8",
        "the file ends after 1 of the 2305843008139952128 entries of section 'PairIJ Coeffs'");
  fs::remove_all(d);
}
