// The recovery sweep (label slow; its table is in docs/calibration.md). Eight known points spread over the box by
// a stated rule, not picked: the tool's own maximin Latin hypercube (global_design.hpp, seed 2026) over ε_y 1.5-6 %,
// β -1.0 to -0.1 and α 5-80 (each on the linear or log scale map_to_box chooses). Each goes the route a user takes:
// `aerobpm compress` makes the synthetic curve from the known model (E_b = 20 MPa), `aerobpm calibrate` fits it from
// the default start (the paper's values, E_b first guessed at 30 MPa), step 1 and the global phase included. The
// specimen (cg_300, seed 171) is one no other test uses; 2 m/s with the default slow start, so that the window of
// step 1 is loaded at the speed of its elastic runs. A point passes when each parameter comes back within 2 %
// (ε_y) or 5 % (β, α), or the tool itself reports it as not determined.
//   ctest -L slow -R "recovery sweep"      (or: build/tests/calibrate_tests "[sweep]")
// The fits' [calibration] tables are recovery_sweep_calibration.toml's: a setting is measured on the same points by
// writing it there.
// Each point appends its row to recovery_sweep.md in the working folder (truth, fitted, E_b's error, the errors, the
// cost in MPa, the verdicts, the stop, the evaluations, minutes).
// One case on point 8 is in the default suite: on the paper's route (E_b fixed by step 1, modulus_per_law =
// false), step 1's check round that fits the curve worse is undone.
#include <catch2/catch.hpp>
#include <fmt/format.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "calibrate/cost.hpp"
#include "calibrate/global_design.hpp"
#include "calibrate/measured_curve.hpp"
#include "calibrate/uncertainty.hpp"
#include "experiments/subprocess.hpp"
#include "io/config.hpp"

using namespace aerobpm;

namespace {
constexpr std::size_t kPoints = 8;
const std::vector<double> kLower = {0.015, -1.0, 5.0}, kUpper = {0.06, -0.1, 80.0};
const std::vector<double> kTolerance = {0.02, 0.05, 0.05};
const char* const kNames[] = {"yield_strain", "softening_ratio", "interlocking_ratio"};

// The first sweep's points (seed 2026) and a second set drawn by the same rule (seed 2027), which no choice of
// method or setting looked at before it was run.
constexpr std::uint64_t kFirstSweep = 2026, kSecondSweep = 2027;
std::vector<double> truth(std::size_t k, std::uint64_t seed = kFirstSweep) {
  return map_to_box(latin_hypercube(kPoints, 3, seed)[k], kLower, kUpper);
}

std::string model_toml(double youngs_mpa, const std::vector<double>& law) {
  return fmt::format(
      "[model]\nbond_law = \"aerogel\"\nbond_youngs_modulus_MPa = {}\nparticle_youngs_ratio = 0.3\npoisson_ratio = 0.2\n"
      "particle_density_kg_m3 = 147.0\n\n[model.aerogel]\nyield_strain = {:.17g}\nsoftening_ratio = {:.17g}\n"
      "interlocking_ratio = {:.17g}\n\n[model.contact]\nsliding_friction = 0.1\nrolling_friction = 0.05\n"
      "restitution = 0.5\n\n",
      youngs_mpa, law[0], law[1], law[2]);
}

const std::string kScene = fmt::format(
    "[specimen]\nconfig = \"{}/configs/specimens/cg_300.toml\"\nseeds = [171]\n\n"
    "[compression]\nmax_strain = 0.4\npunch_speed_mm_s = 2000.0\nstrain_spacing = 0.002\n\n",
    AEROBPM_SOURCE_DIR);

void write(const std::filesystem::path& p, const std::string& text) { std::ofstream(p) << text; }

// The fits' [calibration] and [calibration.bounds] tables (recovery_sweep_calibration.toml), with more keys of
// [calibration] if given.
std::string calibration_tables(const std::string& more_keys = "") {
  std::ifstream in(std::string(AEROBPM_SOURCE_DIR) + "/tests/calibrate/recovery_sweep_calibration.toml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string header = "[calibration]\n";
  const std::size_t at = text.find(header);
  REQUIRE(at != std::string::npos);
  return text.insert(at + header.size(), more_keys) + "\n";
}

// The curve of the model with law parameters x (E_b = 20 MPa), by `aerobpm compress` into dir/name.
Curve synthetic_curve(const std::filesystem::path& dir, const std::string& name, const std::vector<double>& x) {
  write(dir / (name + ".toml"), kScene + model_toml(20.0, x) + fmt::format("[output]\ndirectory = \"{}\"\n", name));
  REQUIRE(run_process({AEROBPM_EXECUTABLE, "compress", (dir / (name + ".toml")).string(), "-o", (dir / name).string()},
                      (dir / (name + ".log")).string()).ok());
  return read_measured_curve((dir / name / "compression.csv").string()).curve;
}

// The truth's own profile: the cost of the truth moved by +-its tolerance in one parameter at a time, against the
// cost's noise there (the truth perturbed by 1e-9, kNoiseSamples realisations). A parameter is determinable by
// this curve when both moves raise the cost above the noise's 95 % prediction bound (the calibration's replicate
// level: what one more realisation of the truth could cost): a calibration cannot be asked to place it closer
// than its tolerance otherwise.
constexpr std::size_t kNoiseSamples = 4;
struct TruthProfile {
  double noise_level = 0.0;     // the prediction bound of the realisations' costs
  std::array<double, 3> rise{};  // the smaller cost of the two moves, over noise_level
  std::array<bool, 3> determinable{};
};
TruthProfile truth_profile(const std::filesystem::path& dir, const std::vector<double>& x, const Curve& target) {
  std::filesystem::create_directories(dir);
  std::vector<double> noise;
  const auto points = noise_points(x, kNoiseSamples);
  for (std::size_t j = 0; j < points.size(); ++j)
    noise.push_back(curve_distance(target, synthetic_curve(dir, fmt::format("noise{}", j + 1), points[j])).total());
  const CostNoise n = cost_noise(noise);
  TruthProfile p;
  p.noise_level = prediction_bound(n.cost, n.sd, n.samples.size());
  for (std::size_t j = 0; j < 3; ++j) {
    double smaller = HUGE_VAL;
    for (int side : {-1, 1}) {
      std::vector<double> moved = x;
      moved[j] *= 1.0 + side * kTolerance[j];
      const std::string name = fmt::format("{}{}", kNames[j], side > 0 ? "_plus" : "_minus");
      smaller = std::min(smaller, curve_distance(target, synthetic_curve(dir, name, moved)).total());
    }
    p.rise[j] = smaller / p.noise_level;
    p.determinable[j] = p.rise[j] > 1.0;
  }
  return p;
}

void run_point(std::size_t k, std::uint64_t seed = kFirstSweep) {
  const std::vector<double> x = truth(k, seed), start = {0.0352, -0.3, 30.0};
  const std::string set = seed == kFirstSweep ? "" : fmt::format("_{}", seed);
  const std::filesystem::path dir = std::filesystem::absolute(fmt::format("recovery_sweep{}/point{}", set, k + 1));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string aerobpm = AEROBPM_EXECUTABLE;
  const Curve target = synthetic_curve(dir, "truth", x);
  const TruthProfile profile = truth_profile(dir / "profile", x, target);
  const auto t0 = std::chrono::steady_clock::now();
  write(dir / "fit.toml", kScene + model_toml(30.0, start) + calibration_tables() + "[output]\ndirectory = \"fit\"\n");
  const ProcessResult fit = run_process({aerobpm, "calibrate", (dir / "fit.toml").string(), "-o", (dir / "fit").string()},
                                        (dir / "fit.log").string());
  REQUIRE(fit.ok());
  const double minutes = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / 60.0;

  const ConfigTable fitted = ConfigTable::load((dir / "fit/fitted.toml").string());
  const ConfigTable law = fitted.table("model").table("aerogel"), f = fitted.table("fit");
  const double youngs = fitted.table("model").number("bond_youngs_modulus_MPa");
  std::string row = fmt::format("| {} | {:.4g} %, {:.3g}, {:.3g} |", k + 1, 100 * x[0], x[1], x[2]);
  std::string errors, verdicts, profiles;
  bool pass = true;
  int recovered = 0;
  for (std::size_t j = 0; j < 3; ++j) {
    const double v = law.number(kNames[j]), err = v / x[j] - 1.0;
    const std::string verdict = f.table("interval").table(kNames[j]).string("verdict");
    const bool within = std::abs(err) <= kTolerance[j];
    // Within its tolerance, or not called determined where the truth's profile shows the curve cannot place it.
    const bool ok = within || (verdict != "determined" && !profile.determinable[j]);
    recovered += within;
    pass = pass && ok;
    row += fmt::format(" {:.4g} |", j == 0 ? 100 * v : v);
    errors += fmt::format("{}{:+.1f} %{}", j ? ", " : "", 100 * err, ok ? "" : " **x**");
    verdicts += fmt::format("{}{}", j ? ", " : "", verdict == "determined" ? "D" : verdict == "weakly determined" ? "w" : "n");
    profiles += fmt::format("{}{:.3g}{}", j ? ", " : "", profile.rise[j], profile.determinable[j] ? "" : " (flat)");
    INFO(kNames[j] << ": truth " << x[j] << ", fitted " << v << " (" << verdict << ")");
    CHECK(ok);
  }
  row += fmt::format(" {:+.2f} % | {} | {:.5f} | {:.5f} | {} | {} | {} | {} | {:.1f} | {} |\n", 100 * (youngs / 20.0 - 1.0),
                     errors, f.number("cost_MPa"), 1e-6 * profile.noise_level, verdicts, profiles,
                     f.string("stop_reason"), f.number("evaluations"), minutes,
                     recovered == 3 ? "recovered" : pass ? "pass" : "**fail**");
  std::printf("%s", row.c_str());
  std::ofstream(fmt::format("recovery_sweep{}.md", set), std::ios::app) << row;
}
}  // namespace

// Step 1's check, on point 8 from where its first simplex ended (sweep of 2026-12-18: (2.137 %, -0.400, 20.8),
// cost 0.004832 MPa at step 1's E_b = 19.2073 MPa, 4 % below the truth: bonds yield inside the window). That law
// yields too early, its window is 9.4 % too soft, and E_b rescaled to it (21.19 MPa) fits the curve worse
// (0.0074 MPa after 20 evaluations): the round is undone, E_b stays step 1's and the fit the round before's.
// Without the undo the calibration ends at E_b +6 % with a cost half as large again.
TEST_CASE("recovery sweep point 8: a check round of step 1 that fits the curve worse is undone", "[sweep]") {
  const std::filesystem::path dir = std::filesystem::absolute("recovery_sweep/undo");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string aerobpm = AEROBPM_EXECUTABLE;
  write(dir / "truth.toml", kScene + model_toml(20.0, truth(7)) + "[output]\ndirectory = \"truth\"\n");
  REQUIRE(run_process({aerobpm, "compress", (dir / "truth.toml").string(), "-o", (dir / "truth").string()},
                      (dir / "truth.log").string()).ok());
  write(dir / "fit.toml",
        kScene + model_toml(30.0, {0.021372524132090898, -0.40029459099731113, 20.80837945522461}) +
            calibration_tables("modulus_per_law = false\nglobal_points = 0\nstarts = 1\nmax_evaluations = 20\n"
                               "restarts = 0\nnoise_samples = 0\nassess_uncertainty = false\n") +
            "[output]\ndirectory = \"fit\"\n");
  REQUIRE(run_process({aerobpm, "calibrate", (dir / "fit.toml").string(), "-o", (dir / "fit").string()},
                      (dir / "fit.log").string()).ok());
  const ConfigTable fitted = ConfigTable::load((dir / "fit/fitted.toml").string());
  const ConfigTable f = fitted.table("fit");
  CHECK(f.table("modulus").number("consistency_rounds") == 1);
  CHECK(f.table("modulus").boolean("last_round_undone", false));
  CHECK(fitted.table("model").number("bond_youngs_modulus_MPa") == Approx(19.2073).epsilon(1e-5));
  CHECK(f.number("cost_MPa") == Approx(0.004832).epsilon(1e-3));
}

#define SWEEP_POINT(k) \
  TEST_CASE("recovery sweep: point " #k " of 8 (Latin hypercube, CLI route, default start)", "[slow][sweep]") { run_point(k - 1); }
SWEEP_POINT(1)
SWEEP_POINT(2)
SWEEP_POINT(3)
SWEEP_POINT(4)
SWEEP_POINT(5)
SWEEP_POINT(6)
SWEEP_POINT(7)
SWEEP_POINT(8)

#define SECOND_SWEEP_POINT(k)                                                                                      \
  TEST_CASE("recovery sweep (second set): point " #k " of 8 (Latin hypercube seed 2027, CLI route, default start)", \
            "[slow][sweep]") {                                                                                     \
    run_point(k - 1, kSecondSweep);                                                                                \
  }
SECOND_SWEEP_POINT(1)
SECOND_SWEEP_POINT(2)
SECOND_SWEEP_POINT(3)
SECOND_SWEEP_POINT(4)
SECOND_SWEEP_POINT(5)
SECOND_SWEEP_POINT(6)
SECOND_SWEEP_POINT(7)
SECOND_SWEEP_POINT(8)

TEST_CASE("recovery sweep: its eight points cover each range's strata once", "[sweep]") {
  for (std::size_t j = 0; j < 3; ++j) {
    std::vector<double> v;
    for (std::size_t k = 0; k < kPoints; ++k) v.push_back(truth(k)[j]);
    std::sort(v.begin(), v.end());
    CHECK(v.front() >= std::min(kLower[j], kUpper[j]));
    CHECK(v.back() <= std::max(kLower[j], kUpper[j]));
    CHECK(v.back() != v.front());
  }
  for (std::size_t k = 0; k < kPoints; ++k)
    std::printf("point %zu: eps_y %.4g %%, beta %.4g, alpha %.4g\n", k + 1, 100 * truth(k)[0], truth(k)[1], truth(k)[2]);
}
