// Declarations bound to members: reading a table into a struct, its key table, writing it back as TOML, the SI
// value of a field; and the bond law registry the variant BondLaw is.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstring>
#include <limits>

#include "io/config.hpp"
#include "kernel/bond_law.hpp"
#include "kernel/params.hpp"

using namespace aerobpm;

namespace {
struct Probe {
  double length = 26.0 * units::mm;
  int steps = 100;
  std::size_t count = 0;  // 0: not given
  bool on = true;
  double limit = std::numeric_limits<double>::infinity();
  static constexpr std::array<Field<Probe>, 5> fields{{
      {{"length_mm", units::mm, 0.1, 1e3, "a length"}, &Probe::length},
      {{"steps", 1.0, 1, 1e6, "a step count"}, &Probe::steps},
      {{"count", 1.0, 2, 1e9, "a count", "from elsewhere"}, &Probe::count},
      {flag("on", "a switch"), &Probe::on},
      {{"limit_s", 1.0, 1e-12, 1e300, "a limit", "none"}, &Probe::limit},
  }};
};

Probe read_probe(const std::string& text) {
  const ConfigTable root = ConfigTable::parse(text, "probe.toml");
  Probe p;
  root.table("probe").read(Probe::fields, p);
  root.finish();
  return p;
}

std::string error_of(const std::string& text) {
  try {
    read_probe(text);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("fields: numbers in SI, integers and booleans by their TOML type, absent keys keep the default",
          "[params]") {
  const Probe p = read_probe("[probe]\nlength_mm = 12.5\nsteps = 7\ncount = 40\non = false\nlimit_s = 1e-6\n");
  CHECK(p.length == 12.5 * 1e-3);
  CHECK(p.steps == 7);
  CHECK(p.count == 40);
  CHECK_FALSE(p.on);
  CHECK(p.limit == 1e-6);
  const Probe d = read_probe("");
  CHECK(d.length == Probe{}.length);
  CHECK(d.count == 0);
  CHECK(std::isinf(d.limit));
}

TEST_CASE("fields: errors name the file, the table, the key, the line, the value and the range", "[params]") {
  CHECK_THAT(error_of("[probe]\n\nlength_mm = 5000\n"),
             Catch::Contains("probe.toml") && Catch::Contains("[probe] length_mm") && Catch::Contains("line 3") &&
                 Catch::Contains("5000") && Catch::Contains("[0.1, 1000]") && Catch::Contains("a length"));
  CHECK_THAT(error_of("[probe]\nsteps = 2.5\n"), Catch::Contains("steps") && Catch::Contains("expected an integer"));
  CHECK_THAT(error_of("[probe]\ncount = 1\n"), Catch::Contains("count") && Catch::Contains("[2, 1000000000]"));
  CHECK_THAT(error_of("[probe]\non = 1\n"), Catch::Contains("on") && Catch::Contains("expected true or false"));
}

TEST_CASE("fields: the key table shows defaults in config units, booleans as true/false, absent meanings",
          "[params]") {
  const std::string table = describe(Fields<Probe>(Probe::fields));
  CHECK_THAT(table, Catch::StartsWith("| key | default | range | meaning |\n|---|---|---|---|\n"));
  CHECK_THAT(table, Catch::Contains("| `length_mm` | 26 | [0.1, 1000] | a length |"));
  CHECK_THAT(table, Catch::Contains("| `steps` | 100 | [1, 1000000] | a step count |"));
  CHECK_THAT(table, Catch::Contains("| `count` | from elsewhere | [2, 1000000000] | a count |"));
  CHECK_THAT(table, Catch::Contains("| `on` | true | bool | a switch |"));
  CHECK_THAT(table, Catch::Contains("| `limit_s` | none | [1e-12, 1e+300] | a limit |"));
  Probe other;
  other.on = false;
  CHECK_THAT(describe(Probe::fields, other), Catch::Contains("| `on` | false | bool | a switch |"));
}

TEST_CASE("fields: TOML text reads back bit for bit, in the fewest digits", "[params]") {
  Probe p;
  p.length = (17.3 / 3.0) * units::mm;  // a value a config in mm can give, but only with all its digits
  p.steps = 12;
  p.count = 5;
  p.on = false;
  p.limit = 1e-7 / 3.0;
  const std::string text = to_toml(Probe::fields, p);
  CHECK_THAT(text, Catch::Contains("steps = 12\ncount = 5\non = false\n"));
  const Probe back = read_probe("[probe]\n" + text);
  CHECK(std::memcmp(&back.length, &p.length, sizeof(double)) == 0);
  CHECK(std::memcmp(&back.limit, &p.limit, sizeof(double)) == 0);
  CHECK(back.steps == 12);
  CHECK(back.count == 5);
  CHECK_FALSE(back.on);
  CHECK(toml_value(Probe::fields[0].spec, 26.0 * units::mm) == "26");  // not 26.000000000000004
}

TEST_CASE("fields: the SI value of a field as a double, and setting it", "[params]") {
  Probe p;
  CHECK(get_si(Probe::fields[0], p) == 26.0 * units::mm);
  CHECK(get_si(Probe::fields[1], p) == 100.0);
  set_si(Probe::fields[1], p, 42.0);
  set_si(Probe::fields[0], p, 0.5);
  CHECK(p.steps == 42);
  CHECK(p.length == 0.5);
}

TEST_CASE("bond laws: the variant is the registry", "[params][bond_law]") {
  CHECK(bond_law_names() == std::vector<std::string_view>{"aerogel", "aerogel_stress_yield", "linear_elastic"});
  CHECK(bond_law_name(BondLaw{}) == "aerogel");  // the first law is the default
  CHECK(std::get<AerogelStressYieldLaw>(bond_law_named("aerogel_stress_yield")) == AerogelStressYieldLaw{});
  CHECK(parameter_count(bond_law_named("linear_elastic")) == 0);
  BondLaw law = AerogelLaw{0.04, -0.7, 65.0};
  CHECK(parameter_spec(law, 1).key == "softening_ratio");
  CHECK(parameter(law, 2) == 65.0);
  set_parameter(law, 0, 0.05);
  CHECK(std::get<AerogelLaw>(law) == AerogelLaw{0.05, -0.7, 65.0});
  BondLaw stress = AerogelStressYieldLaw{};
  CHECK(parameter(stress, 0) == 2e6);  // SI: the key is in MPa
  CHECK(parameter_spec(stress, 0).to_si == 1e6);
}
