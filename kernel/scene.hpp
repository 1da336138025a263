#pragma once
// A scene: everything a run needs. Particles and bonds, walls, the laws, and the effects the scene calls for.
// An effect that is off is not compiled into the inner loops of that run (see simulation.cpp).
#include <array>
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
  static constexpr std::array<Field<Effects>, 6> fields{{
      {flag("particle_contacts", "Hertz-Mindlin contacts between particles (bonded pairs included)"),
       &Effects::particle_contacts},
      {flag("wall_contacts", "Hertz-Mindlin contacts between particles and walls"), &Effects::wall_contacts},
      {flag("rolling_resistance", "constant-torque rolling friction in those contacts"), &Effects::rolling_resistance},
      {flag("tensile_breakage", "bonds break above break_strain (off in the paper)"), &Effects::tensile_breakage},
      {flag("gravity", "gravity along -z"), &Effects::gravity},
      {flag("damping", "Cundall local non-viscous damping (solver.local_damping), for quasi-static runs"),
       &Effects::damping},
  }};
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
  // The gap of the contact list, refreshed from the Verlet list when a pair it left out may have closed it
  // (list_drift.hpp; a fraction of the smallest radius); 0, or at least skin_ratio, computes every Verlet
  // candidate (no refresh).
  double contact_gap_ratio = 0.05;
  // Cundall local damping coefficient (used with Effects::damping).
  double local_damping = 0.7;
  // A particle moving more than this fraction of its radius in one step means the run is unstable.
  double max_step_displacement_ratio = 0.25;
  static constexpr std::array<Field<SolverSettings>, 8> fields{{
      {{"time_step_safety", 1.0, 1e-3, 10.0, "fraction of the stable time step bound used"},
       &SolverSettings::time_step_safety},
      {{"time_step_interval", 1.0, 1, 1e9, "steps between full time-step estimates"},
       &SolverSettings::time_step_interval},
      {{"rayleigh_fraction", 1.0, 1e-3, 10.0, "cap dt at this fraction of the Rayleigh time (contacts)"},
       &SolverSettings::rayleigh_fraction},
      {{"max_time_step_s", 1.0, 1e-12, 1e300, "upper limit on the time step", "none"}, &SolverSettings::max_time_step},
      {{"skin_ratio", 1.0, 0.0, 10.0, "Verlet skin / smallest particle radius"}, &SolverSettings::skin_ratio},
      {{"contact_gap_ratio", 1.0, 0.0, 10.0,
        "gap of the contact list refreshed from the Verlet list / smallest radius; 0 computes every candidate"},
       &SolverSettings::contact_gap_ratio},
      {{"local_damping", 1.0, 0.0, 0.99, "Cundall local damping coefficient (effects.damping)"},
       &SolverSettings::local_damping},
      {{"max_step_displacement_ratio", 1.0, 1e-6, 10.0,
        "a particle moving more than this fraction of its radius in one step stops the run as unstable"},
       &SolverSettings::max_step_displacement_ratio},
  }};
};

struct Scene {
  Particles particles;
  Bonds bonds;
  std::vector<Wall> walls;
  BondLaw bond_law;
  ContactLaw contact_law;
  double break_strain = std::numeric_limits<double>::infinity();  // tensile strain, with tensile_breakage
  Vec3 gravity = Vec3(0.0, 0.0, -9.81);
  Effects effects;
  SolverSettings solver;
};

}  // namespace aerobpm
