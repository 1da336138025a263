#pragma once
// A scene: everything a run needs. Particles and bonds, walls, the laws, and the effects the scene calls for.
// An effect that is off is not compiled into the inner loops of that run (see simulation.cpp).
#include <limits>
#include <string>
#include <vector>

#include "kernel/bond_law.hpp"
#include "kernel/bonds.hpp"
#include "kernel/hertz_mindlin.hpp"
#include "kernel/particles.hpp"
#include "kernel/walls.hpp"

namespace aerobpm {

struct Effects {
  bool particle_contacts = true;   // Hertz-Mindlin between particles (bonded pairs included)
  bool wall_contacts = true;       // Hertz-Mindlin between particles and walls
  bool rolling_resistance = true;  // constant-torque rolling friction in those contacts
  bool tensile_breakage = false;   // bonds break above Scene::break_strain (off in the paper)
  bool gravity = false;
  bool damping = false;            // Cundall local non-viscous damping, for quasi-static runs
  std::string describe() const;
};

struct SolverSettings {
  // Fraction of the stable time step bound (time_step.hpp). The bound is rigorous for the linearised system;
  // the margin covers contact damping and stiffening between two estimates.
  double time_step_safety = 0.8;
  // Steps between full time-step estimates (bond state changes update it at once; contacts at these checks).
  int time_step_interval = 100;
  // While contacts are active, also dt <= rayleigh_fraction * Rayleigh time (common DEM practice).
  double rayleigh_fraction = 0.3;
  // Upper limit on the time step (s), for protocols that need a finer sampling; infinite by default.
  double max_time_step = std::numeric_limits<double>::infinity();
  // Verlet skin as a fraction of the smallest particle radius.
  double skin_ratio = 0.15;
  // Cundall local damping coefficient (used with Effects::damping).
  double local_damping = 0.7;
  // A particle moving more than this fraction of its radius in one step means the run is unstable.
  double max_step_displacement_ratio = 0.25;
};

struct Scene {
  Particles particles;
  Bonds bonds;
  std::vector<Wall> walls;
  BondLawChoice bond_law;
  ContactLaw contact_law = ContactLaw::from(default_values(ContactLaw::params));
  double break_strain = std::numeric_limits<double>::infinity();  // tensile strain, with tensile_breakage
  Vec3 gravity = Vec3(0.0, 0.0, -9.81);
  Effects effects;
  SolverSettings solver;
};

}  // namespace aerobpm
