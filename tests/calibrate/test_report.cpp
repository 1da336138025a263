// fitted.toml must give back the calibrated model bit for bit: the DEM run is chaotic, so a model rounded in its
// last digits does not reproduce the calibrated curve (docs/identifiability.md).
#include <catch2/catch.hpp>

#include <cmath>

#include "calibrate/report.hpp"
#include "io/config.hpp"

using namespace aerobpm;

TEST_CASE("fitted.toml reads back as the same model, bit for bit", "[report]") {
  ModelSpec m;
  m.bond_youngs = 16.83712345678901e6;
  m.particle_youngs_ratio = 0.3;
  m.bond_law = AerogelLaw{0.0377793123456789, -0.47347612345678, 41.836412345678};
  for (double e : {m.bond_youngs, std::nextafter(m.bond_youngs, 0.0), 7.1e6 / 3.0, 1e6 * 0.1 + 1e-9}) {
    m.bond_youngs = e;
    const ConfigTable t = ConfigTable::parse(model_toml(m), "fitted.toml");
    const ModelSpec back = read_model(t);
    CHECK(back.bond_youngs == m.bond_youngs);
    CHECK(back.bond_law == m.bond_law);
    CHECK(back.particle_youngs_ratio == m.particle_youngs_ratio);
    CHECK(back.contact.restitution == m.contact.restitution);
  }
  m.bond_law = AerogelStressYieldLaw{2.3456789e6 / 7.0, -0.3, 30.0};
  const ModelSpec back = read_model(ConfigTable::parse(model_toml(m), "fitted.toml"));
  CHECK(back.bond_law == m.bond_law);
}
