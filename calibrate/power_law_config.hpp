#pragma once
// The Eq. 1 power law as a config gives it, shared by `predict` ([prediction.power_law]) and a joint calibration
// ([calibration.power_law]):
//   data = "../curves/modulus_vs_density.csv"   # (density, modulus) pairs that a and b are fitted to
//   # or: a = -11.25, b = 3.11                   # given
// and the density of a measured curve from its "# density_kg_m3 = ..." header.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "calibrate/power_law.hpp"
#include "io/config.hpp"

namespace aerobpm {

struct PowerLawConfig {
  PowerLaw law;
  std::string data;  // empty: a and b given
  std::optional<std::pair<double, double>> data_densities;  // the data's lowest and highest density (kg/m^3)
};

PowerLawConfig read_power_law_config(const ConfigTable& t, const std::string& base_dir);
std::vector<KeyRow> power_law_key_rows();
// The law in words for logs and reports: fitted to its data with standard errors, or given.
std::string describe_power_law(const PowerLawConfig& c);

// An aerogel's density: lighter than the solid it is made of (alginate about 1,600 kg/m^3); beyond that a typo or
// a wrong unit.
inline constexpr ParamSpec kAerogelDensity{"density_kg_m3", 1.0, 0.1, 2000.0, "aerogel density", "from its curve's header"};
// The density in a curve's header (0 when there is none), inside kAerogelDensity's range.
double density_from_curve(const std::string& path);

}  // namespace aerobpm
