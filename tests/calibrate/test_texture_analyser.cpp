// Curves from a texture analyser's exports (calibrate/texture_analyser.hpp): a synthetic export of a known law
// recovered to rounding, the split at the turning point, the mean and sample standard deviation of replicates,
// the accepted layouts, and every error naming its file and line.
#include <catch2/catch.hpp>

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "calibrate/measured_curve.hpp"
#include "calibrate/texture_analyser.hpp"
#include "tests/scratch.hpp"

using namespace aerobpm;
using Catch::Contains;
namespace fs = std::filesystem;

namespace {
constexpr double kDiameter = 10e-3, kHeight = 20e-3;  // m
const double kArea = std::numbers::pi * kDiameter * kDiameter / 4.0;

TextureOptions options(double spacing = 0.005) {
  TextureOptions o;
  o.diameter = kDiameter, o.height = kHeight, o.strain_spacing = spacing;
  return o;
}

// A loading law and an unloading law (Pa) that a linear interpolation cannot reproduce between points.
// Both start above 0 (a seating stress) so that an offset of -0.01 MPa leaves the contact on the first row.
double load_law(double e) { return 2e4 + 2e6 * e + 5e6 * e * e; }
double unload_law(double e) { return e > 0.25 ? load_law(0.4) * std::pow((e - 0.25) / 0.15, 2.0) : 0.0; }

// An export of rows at the strains given (loading up to 0.4, then unloading), force in N, travel in mm, with a
// preamble and a time column; offset (Pa) is added to every stress.
std::string export_text(const std::vector<double>& load, const std::vector<double>& unload, double offset = 0.0) {
  std::string s = "\"Project: alginate\"\n\"Speed: 0.5 mm/sec\"\n\n\"Force (N)\",\"Distance (mm)\",\"Time (sec)\"\n";
  double time = 0.0;
  for (double e : load)
    s += fmt::format("{:.17g},{:.17g},{:.2f}\n", (load_law(e) + offset) * kArea, e * kHeight * 1e3, time += 1.0);
  for (double e : unload)
    s += fmt::format("{:.17g},{:.17g},{:.2f}\n", (unload_law(e) + offset) * kArea, e * kHeight * 1e3, time += 1.0);
  return s;
}

std::vector<double> steps(double from, double to, double h) {
  std::vector<double> v;
  const long n = std::lround(std::abs(to - from) / h);
  for (long k = 0; k <= n; ++k) v.push_back(from + (to > from ? 1.0 : -1.0) * h * static_cast<double>(k));
  return v;
}

const std::string kLoadUnload = export_text(steps(0.0, 0.4, 0.005), steps(0.395, 0.2, 0.005));

Replicate replicate(const std::string& text, const TextureOptions& o = options(), const std::string& name = "r.csv") {
  return replicate_curve(parse_texture_export(text, name, o), o);
}

// The text with line `line` (counted from 1) replaced.
std::string with_line(const std::string& text, int line, const std::string& replacement) {
  std::size_t pos = 0;
  for (int k = 1; k < line; ++k) pos = text.find('\n', pos) + 1;
  return text.substr(0, pos) + replacement + text.substr(text.find('\n', pos));
}
}  // namespace

TEST_CASE("texture export: a known law is recovered to rounding on the grid", "[texture]") {
  const TextureCurve c = average_replicates({replicate(kLoadUnload)}, options());
  const CurveBranch& load = c.curve.load;
  REQUIRE(load.size() == 81);
  for (std::size_t k = 0; k < load.size(); ++k) {
    CHECK(load.strain[k] == Approx(0.005 * static_cast<double>(k)).margin(1e-15));
    CHECK(load.stress[k] == Approx(load_law(load.strain[k])).epsilon(1e-12).margin(1e-6));
    CHECK(load.stress_std[k] == 0.0);
  }
  const CurveBranch& unload = c.curve.unload;
  REQUIRE(unload.size() == 41);
  CHECK(unload.strain.front() == Approx(0.4));
  CHECK(unload.strain.back() == Approx(0.2));
  for (std::size_t k = 0; k < unload.size(); ++k) {
    CHECK(unload.strain[k] == Approx(0.4 - 0.005 * static_cast<double>(k)).margin(1e-12));
    CHECK(unload.stress[k] == Approx(unload_law(unload.strain[k])).epsilon(1e-12).margin(1e-6));
  }
  REQUIRE(c.warnings.size() == 1);
  CHECK_THAT(c.warnings[0], Contains("one replicate (r.csv)"));
}

TEST_CASE("texture export: between rows the stress is interpolated linearly", "[texture]") {
  // Rows every 0.01, a grid of 0.005: a grid point between two rows is their mean.
  const Replicate r = replicate(export_text(steps(0.0, 0.4, 0.01), steps(0.39, 0.2, 0.01)));
  const TextureCurve c = average_replicates({r}, options());
  CHECK(c.curve.load.strain[3] == Approx(0.015));
  CHECK(c.curve.load.stress[3] == Approx(0.5 * (load_law(0.01) + load_law(0.02))));
  CHECK(c.curve.unload.strain[1] == Approx(0.395));
  CHECK(c.curve.unload.stress[1] == Approx(0.5 * (unload_law(0.4) + unload_law(0.39))));
}

TEST_CASE("texture export: split at the largest travel; pauses and jitter skipped", "[texture]") {
  // Line 1 the header, the rows from line 2: a pause (the same travel twice) and a step back on the way up, a
  // step back on the way down.
  std::string text = "Force (N),Distance (mm)\n";  // line 1
  const std::vector<std::pair<double, double>> rows = {
      {0.0, 0.0}, {1.0, 1.0}, {1.5, 1.0}, {2.0, 2.0}, {1.9, 1.9}, {3.0, 3.0},  // lines 2-7: loading
      {2.0, 2.5}, {2.1, 2.6}, {1.0, 2.0}, {0.0, 1.0}};                         // lines 8-11: unloading
  for (const auto& [f, t] : rows) text += fmt::format("{},{}\n", f, t);
  const Replicate r = replicate(text);
  CHECK(r.contact_line == 2);
  CHECK(r.turn_line == 7);
  const std::vector<double> load_travel = {0.0, 1.0, 2.0, 3.0}, unload_travel = {3.0, 2.5, 2.0, 1.0};
  REQUIRE(r.curve.load.size() == load_travel.size());
  REQUIRE(r.curve.unload.size() == unload_travel.size());
  for (std::size_t k = 0; k < load_travel.size(); ++k)
    CHECK(r.curve.load.strain[k] == Approx(load_travel[k] * 1e-3 / kHeight));
  for (std::size_t k = 0; k < unload_travel.size(); ++k)
    CHECK(r.curve.unload.strain[k] == Approx(unload_travel[k] * 1e-3 / kHeight));
  CHECK(r.curve.load.stress[1] == Approx(1.0 / kArea));  // the first row at 1 mm, not the second
  CHECK(r.curve.unload.stress.front() == Approx(3.0 / kArea));
  CHECK(r.curve.unload.stress[1] == Approx(2.0 / kArea));
}

TEST_CASE("texture export: the travel's zero is the first row at the trigger force", "[texture]") {
  const std::string text = "force_N,travel_mm\n0.001,5.0\n0.02,5.5\n0.05,6.0\n1.0,7.0\n2.0,8.0\n1.0,7.5\n0.0,6.0\n";
  TextureOptions o = options();
  o.trigger_force = 0.05;
  const Replicate r = replicate(text, o);
  CHECK(r.contact_line == 4);
  CHECK(r.curve.load.strain.front() == 0.0);
  CHECK(r.curve.load.stress.front() == Approx(0.05 / kArea));
  CHECK(r.curve.load.strain.back() == Approx(2e-3 / kHeight));
  CHECK(r.curve.unload.strain.back() == Approx(0.0));  // back to the contact's travel
  // Without a trigger the first row is the contact.
  CHECK(replicate(text).curve.load.strain.back() == Approx(3e-3 / kHeight));
  o.trigger_force = 5.0;
  CHECK_THROWS_WITH(replicate(text, o), Contains("r.csv: the force never reaches the trigger force 5 N") &&
                                            Contains("its largest is 2 N, line 6"));
}

TEST_CASE("texture export: two replicates offset by +-x give the mean and the sample sd x sqrt(2)", "[texture]") {
  const double x = 0.01e6;  // Pa
  const std::vector<Replicate> r = {replicate(export_text(steps(0.0, 0.4, 0.005), steps(0.395, 0.2, 0.005), x)),
                                    replicate(export_text(steps(0.0, 0.4, 0.005), steps(0.395, 0.2, 0.005), -x))};
  const TextureCurve c = average_replicates(r, options());
  CHECK(c.warnings.empty());
  for (const CurveBranch* b : {&c.curve.load, &c.curve.unload})
    for (std::size_t k = 0; k < b->size(); ++k) {
      const double law = b == &c.curve.load ? load_law(b->strain[k]) : unload_law(b->strain[k]);
      CHECK(b->stress[k] == Approx(law).margin(1e-6));
      CHECK(b->stress_std[k] == Approx(x * std::sqrt(2.0)).epsilon(1e-9));
    }
  // Three: the sd of {+x, 0, -x} with n - 1 is x.
  const std::vector<Replicate> three = {r[0], replicate(kLoadUnload), r[1]};
  CHECK(average_replicates(three, options()).curve.load.stress_std[40] == Approx(x).epsilon(1e-9));
}

TEST_CASE("texture export: replicates of different reach share the range all of them cover", "[texture]") {
  const Replicate a = replicate(kLoadUnload, options(), "a.csv");
  const Replicate b = replicate(export_text(steps(0.0, 0.3, 0.005), steps(0.295, 0.1, 0.005)), options(), "b.csv");
  const TextureCurve c = average_replicates({a, b}, options());
  CHECK(c.curve.load.strain.back() == Approx(0.3));
  CHECK(c.curve.unload.strain.front() == Approx(0.3));
  CHECK(c.curve.unload.strain.back() == Approx(0.2));  // a returns only to 0.2
  REQUIRE(c.warnings.size() == 2);
  CHECK_THAT(c.warnings[0], Contains("from 0.3 (b.csv) to 0.4 (a.csv): the curve ends at 0.3"));
  CHECK_THAT(c.warnings[1], Contains("from 0.1 (b.csv) to 0.2 (a.csv): the unloading branch ends at 0.2"));
  // The grid ends where the range ends, between its steps too.
  const TextureCurve fine = average_replicates({a}, options(0.003));
  CHECK(fine.curve.load.strain.back() == Approx(0.4));
  CHECK(fine.curve.load.strain[fine.curve.load.size() - 2] == Approx(0.399));
  CHECK(fine.curve.unload.strain[1] == Approx(0.399));
  CHECK(fine.curve.unload.strain.back() == Approx(0.2));
  // No common unloading range: a unloads only to 0.35, b reaches only 0.3.
  const Replicate shallow =
      replicate(export_text(steps(0.0, 0.4, 0.005), steps(0.395, 0.35, 0.005)), options(), "s.csv");
  CHECK_THROWS_WITH(average_replicates({shallow, b}, options()),
                    Contains("share no strain range: s.csv unloads only to 0.35, and b.csv reaches only 0.3"));
}

TEST_CASE("texture export: layouts of other instruments", "[texture]") {
  // The travel (m) and the force (N) at the turning point.
  const auto check_turn = [](const std::string& text, double travel, double force,
                             const TextureOptions& o = options()) {
    const Replicate r = replicate(text, o);
    CHECK(r.curve.load.strain.back() * kHeight == Approx(travel));
    CHECK(r.curve.load.stress.back() * kArea == Approx(force));
  };
  // Zwick in a German locale: semicolons, decimal commas, German names with '/' units.
  check_turn("Standardkraft / N;Standardweg / mm\n0,0;0,0\n1,5;2,5\n0,5;1,0\n", 2.5e-3, 1.5);
  // Instron Bluehill: a line of units after the names, the force in kN, other columns.
  check_turn("Time,Extension,Load,Strain\n(s),(mm),(kN),(%)\n0,0,0,0\n1,1.0,0.002,5\n2,0.5,0.001,2\n", 1e-3, 2.0);
  // Exponent with the force in grams, tab-separated.
  check_turn("Force (g)\tDistance (mm)\n0\t0\n1000\t2\n500\t1\n", 2e-3, 9.80665);
  // Names the reader does not know, given with the options; units in brackets.
  TextureOptions o = options();
  o.force_column = "F [N]", o.travel_column = "s [um]";
  check_turn("F [N],s [um]\n0,0\n3,2000\n1,1000\n", 2e-3, 3.0, o);
  // A byte-order mark and CRLF line ends.
  const std::string bom = "\xEF\xBB\xBF";
  check_turn(bom + "Load (N),Displacement (mm)\r\n0,0\r\n2,1\r\n1,0.5\r\n", 1e-3, 2.0);
}

TEST_CASE("texture export: bad files are refused naming the file, the line and the column", "[texture]") {
  const TextureOptions o = options();
  const std::string good = "Force (N),Distance (mm),Time (s)\n0,0,0\n1,1,1\n2,2,2\n1,1,3\n0,0.5,4\n";
  const auto parse = [&](const std::string& text, const TextureOptions& opt) {
    return parse_texture_export(text, "f.csv", opt);
  };
  const auto refuse = [&](const std::string& text) { return replicate(text, o, "f.csv"); };
  CHECK_THROWS_WITH(parse("F,s\n0,0\n1,1\n", o),
                    Contains("f.csv:2: a row of numbers before the header (line 1, 'F,s', has no force column and "
                             "no travel column)") &&
                        Contains("force (force, load, standard force") && Contains("--force-column"));
  TextureOptions named = o;
  named.force_column = "Kraft1";
  CHECK_THROWS_WITH(parse("Notes\nKraft,Weg\n1,1\n", named),
                    Contains("f.csv:3:") && Contains("line 2, 'Kraft,Weg', has no column 'Kraft1' (--force-column)"));
  CHECK_THROWS_WITH(parse("Force (N),Load (N),Distance (mm)\n", o),
                    Contains("f.csv:1: two force columns, 'Force (N)' and 'Load (N)': choose one with --force-column"));
  CHECK_THROWS_WITH(parse("Force (lbs),Distance (mm)\n0,0\n1,1\n", o),
                    Contains("f.csv:1: column 'Force (lbs)': 'lbs' is not a force unit (accepted: N, kN, mN, g"));
  CHECK_THROWS_WITH(parse("Force,Distance\n(N),(s)\n0,0\n1,1\n", o),
                    Contains("f.csv:2: column 'Distance': 's' is not a length unit"));
  CHECK_THROWS_WITH(parse(with_line(good, 4, "abc,2,2"), o),
                    Contains("f.csv:4: force 'abc' (column 'Force (N)') is not a number"));
  CHECK_THROWS_WITH(parse(with_line(good, 3, "1,inf,1"), o),
                    Contains("f.csv:3: travel 'inf' (column 'Distance (mm)') is not finite"));
  CHECK_THROWS_WITH(parse(with_line(good, 3, "1,nan,1"), o),
                    Contains("f.csv:3: travel 'nan'") && Contains("not finite"));
  CHECK_THROWS_WITH(parse(with_line(good, 5, "1,1"), o),
                    Contains("f.csv:5: 2 fields, but the header (line 1) names 3"));
  CHECK_THROWS_WITH(parse("Force (N),Distance (mm)\n1,1\n", o),
                    Contains("f.csv:2: 1 data row(s) after the header (line 1): a curve needs at least 2"));
  CHECK_THROWS_WITH(parse("just some text\n", o), Contains("f.csv: no header line and no data"));
  CHECK_THROWS_WITH(read_texture_export("/nonexistent/t.csv", o), Contains("/nonexistent/t.csv: cannot open"));
  CHECK_THROWS_WITH(refuse(with_line(good, 6, "-0.05,0.5,4")),
                    Contains("f.csv:6: force -0.05 N (column 'Force (N)') is below -0.01 times the largest force 2 N "
                             "(line 4)"));
  CHECK_NOTHROW(refuse(with_line(good, 6, "-0.01,0.5,4")));  // noise
  CHECK_THROWS_WITH(refuse("Force (N),Distance (mm)\n0,0\n-1,1\n-2,2\n"), Contains("f.csv: no positive force"));
  CHECK_THROWS_WITH(refuse("Force (N),Distance (mm)\n1,2\n2,1\n3,0\n"),
                    Contains("f.csv:2: the travel (column 'Distance (mm)') never increases after the contact"));
  const std::string loading = "Force (N),Distance (mm)\n0,0\n1,1\n2,2\n2,2\n";
  CHECK_THROWS_WITH(refuse(loading), Contains("f.csv:4: the travel (column 'Distance (mm)') never turns") &&
                                         Contains("the last row is line 5") && Contains("--loading-only"));
  CHECK_THROWS_WITH(refuse("Force (N),Distance (mm)\n0,0\n1,10\n2,20\n1,10\n"),
                    Contains("f.csv:4: travel 20 mm from the contact (line 2) is a strain of 1, not below 1"));
  // A loading-only curve when asked for.
  TextureOptions load_only = o;
  load_only.loading_only = true;
  const Replicate r = replicate(loading, load_only, "f.csv");
  CHECK(r.curve.load.size() == 3);
  CHECK(r.curve.unload.empty());
}

TEST_CASE("texture export: the command's conversion writes a curve read_measured_curve reads", "[texture]") {
  const fs::path dir = testing::scratch("texture");
  testing::write(dir / "a.csv", export_text(steps(0.0, 0.4, 0.005), steps(0.395, 0.2, 0.005), 1e4));
  testing::write(dir / "b.csv", export_text(steps(0.0, 0.4, 0.005), steps(0.395, 0.2, 0.005), -1e4));
  const std::string a = (dir / "a.csv").string(), b = (dir / "b.csv").string(), out = (dir / "curve.csv").string();
  TextureOptions o = options();
  o.density = 53.0;
  const TextureCurveResult r = curve_from_texture({a, b}, out, o);
  CHECK(r.replicates.size() == 2);
  const MeasuredCurve m = read_measured_curve(out);
  CHECK(m.curve.load.size() == 81);
  CHECK(m.curve.unload.size() == 41);
  CHECK(m.curve.load.stress[40] == Approx(load_law(0.2)).epsilon(1e-7));
  CHECK(m.curve.load.stress_std[40] == Approx(1e4 * std::sqrt(2.0)).epsilon(1e-7));
  CHECK(m.metadata.at("samples") == "2");
  CHECK(*m.number("diameter_mm") == 10.0);
  CHECK(*m.number("height_mm") == 20.0);
  CHECK(*m.number("density_kg_m3") == 53.0);
  CHECK(m.metadata.at("source_1") == a);
  CHECK(m.metadata.at("source_2") == b);
  CHECK(m.metadata.at("source_1_sha256").size() == 64);
  CHECK(m.metadata.at("source_2_columns") == "force 'Force (N)', travel 'Distance (mm)' (header line 4)");

  // A refused conversion leaves the previous curve as it was.
  const std::string before = testing::read(out);
  testing::write(dir / "bad.csv", "Force (N),Distance (mm)\n0,0\n1,1\n");
  CHECK_THROWS_WITH(curve_from_texture({a, (dir / "bad.csv").string()}, out, o), Contains("never turns"));
  CHECK(testing::read(out) == before);
  CHECK_THROWS_WITH(curve_from_texture({a, b, a}, out, o), Contains(a + " is given twice (replicates 1 and 3)"));
  fs::copy_file(a, dir / "copy.csv");
  CHECK_THROWS_WITH(curve_from_texture({a, (dir / "copy.csv").string()}, out, o),
                    Contains("copy.csv has the same bytes as " + a + " (replicate 1)"));
  CHECK_THROWS_WITH(curve_from_texture({a, b}, b, o), Contains("the output " + b + " is replicate 2's export"));
  CHECK_THROWS_WITH(curve_from_texture({a, b}, (dir / "nowhere" / "c.csv").string(), o),
                    Contains("cannot write the curve: folder") && Contains("does not exist"));
  CHECK(testing::read(out) == before);

  // Loading only: read back with the loading branch alone required.
  o.loading_only = true;
  curve_from_texture({a, b}, out, o);
  const MeasuredCurve l = read_measured_curve(out, RequiredBranches::loading);
  CHECK(l.curve.load.size() == 81);
  CHECK(l.curve.unload.empty());
  fs::remove_all(dir);
}

TEST_CASE("texture export: the example exports under tests/data/texture", "[texture]") {
  const std::string data = std::string(AEROBPM_SOURCE_DIR) + "/tests/data/texture/";
  const fs::path dir = testing::scratch("texture_example");
  const std::string out = (dir / "alginate.csv").string();
  TextureOptions o = options(0.01);
  o.diameter = 12e-3, o.height = 10e-3;
  const TextureCurveResult r =
      curve_from_texture({data + "alginate_replicate_1.csv", data + "alginate_replicate_2.csv"}, out, o);
  CHECK(r.curve.warnings.empty());
  for (const Replicate& x : r.replicates) {
    CHECK(x.contact_line == 6);
    CHECK(x.turn_line == 26);
  }
  const MeasuredCurve m = read_measured_curve(out);
  CHECK(m.curve.load.strain.back() == Approx(0.4));
  CHECK(m.curve.unload.strain.back() == 0.0);  // both return to the contact's travel
  // The first row's force is the trigger's 0.05 N: a stress of 0.05 N / 113 mm^2.
  CHECK(m.curve.load.stress.front() == Approx(0.05 / (std::numbers::pi * 36e-6)).epsilon(1e-6));
  // At 40 %, 0.09 + 0.25 * 0.37 + 2 * 0.37^3 MPa and 0.94 times it.
  const double top = 0.09e6 + 0.25e6 * 0.37 + 2e6 * 0.37 * 0.37 * 0.37;
  CHECK(m.curve.load.stress.back() == Approx(0.97 * top).epsilon(2e-4));
  CHECK(m.curve.load.stress_std.back() == Approx(0.06 * top / std::sqrt(2.0)).epsilon(2e-3));
  fs::remove_all(dir);
}
