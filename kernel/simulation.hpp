#pragma once
// The time-step loop. Velocity Verlet (kick-drift-kick) for translation and rotation of spheres; forces in two
// phases without atomics: (1) every bond, contact and wall contact writes its own slot, (2) every particle sums
// its slots in a fixed order. The result is bitwise independent of the number of OpenMP threads.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "kernel/bond_forces.hpp"
#include "kernel/contact_forces.hpp"
#include "kernel/energy.hpp"
#include "kernel/list_drift.hpp"
#include "kernel/neighbor_list.hpp"
#include "kernel/scene.hpp"
#include "kernel/time_step.hpp"

namespace aerobpm {

// A run that became unstable or was given an inconsistent scene. what() names the step, the time and the
// particle or bond.
class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Simulation {
 public:
  explicit Simulation(Scene scene);

  void step();
  void advance(std::uint64_t steps);

  const Scene& scene() const { return scene_; }
  // Mutable access between steps: wall velocities, prescribed particle velocities.
  Wall& wall(std::size_t k) { return scene_.walls.at(k); }
  Particles& particles() { return scene_.particles; }
  const Particles& particles() const { return scene_.particles; }
  const Bonds& bonds() const { return scene_.bonds; }

  double time() const { return time_; }
  double time_step() const { return dt_; }
  std::uint64_t step_count() const { return steps_; }
  const TimeStepEstimate& time_step_estimate() const { return estimate_; }
  std::uint64_t neighbor_builds() const { return neighbor_builds_; }
  std::uint64_t contact_list_refreshes() const { return contact_refreshes_; }
  // The pairs whose contacts are computed: the Verlet list, or its part within solver.contact_gap_ratio.
  const PairList& pairs() const { return pairs_; }
  const PairList& verlet_pairs() const { return contact_gap_ > 0.0 ? verlet_ : pairs_; }
  const WallPairList& wall_pairs() const { return wall_pairs_; }
  // The contact slots of the last step (force, moments, current normal stiffness; 0 when not touching).
  const ContactSlots& pair_slots() const { return pair_slots_; }
  const ContactSlots& wall_slots() const { return wall_slots_; }
  const BondSlots& bond_slots() const { return bond_slots_; }  // per-bond force and moments of the last step
  std::size_t count_bonds(BondStatus s) const;
  std::size_t active_contacts() const;

  Energy energy() const;
  // Recomputes the time step from the current state (done automatically every solver.time_step_interval steps).
  void update_time_step();

 private:
  void validate() const;
  void build_bond_incidence();
  void rebuild_neighbors();
  void rebuild_wall_list();
  void refresh_contact_list();
  void update_lists();  // rebuilds or refreshes the lists whose particles have moved too far
  bool wall_contacts_on() const { return scene_.effects.wall_contacts && !scene_.walls.empty(); }
  void kick_and_drift();
  BondPassResult compute_forces(double dt);
  void gather(bool kick);
  [[noreturn]] void report_instability(std::uint32_t particle) const;
  std::array<double, 3> status_ratios() const;
  ContactState contact_state() const;
  // After bonds changed state: moves their weights in the mass split and bounds every interaction of their
  // particles again (the others' bounds are unchanged); lowers the step from the next one on if needed.
  void follow_state_changes();

  Scene scene_;
  BondStiffness stiffness_;
  BondSlots bond_slots_;
  std::vector<std::uint32_t> bond_start_, bond_entries_;  // per particle: (bond << 1) | is_second, ascending

  CellGrid grid_;
  PairList verlet_;                 // with a contact list: the Verlet list it is refreshed from
  PairConstants verlet_constants_;  // and the law's constants of its pairs
  PairList pairs_;                  // the pairs computed every step (below: their springs, constants, slots)
  std::vector<Vec3> pair_springs_;
  PairConstants pair_constants_;
  ContactSlots pair_slots_;
  WallPairList wall_pairs_;
  std::vector<Vec3> wall_springs_;
  ContactSlots wall_slots_;
  // How far the particles have moved since each list was built, and the largest |u|^2 and |e|^2 of the last
  // drift: the Verlet list (margin skin_) and the contact list (contact_gap_) by list_drift.hpp's test, the wall
  // list (skin_, the walls' own travel included) by the plain test.
  ListDrift verlet_drift_, contact_drift_;
  std::vector<Vec3> wall_reference_, reference_wall_points_;
  double verlet_moved2_ = 0.0, verlet_residual2_ = 0.0, contact_moved2_ = 0.0, contact_residual2_ = 0.0;
  double wall_moved2_ = 0.0;
  double skin_ = 0.0;
  double r_max_ = 0.0;        // the largest particle radius
  double contact_gap_ = 0.0;  // of the contact list; 0 without one (pairs_ is then the Verlet list)
  std::vector<std::uint32_t> contact_from_;  // index in verlet_ of each pair of pairs_
  PairList contact_scratch_;                 // the list before the last refresh, reused by the next one
  std::uint64_t contact_refreshes_ = 0;

  TimeStepEstimate estimate_;
  std::vector<BondStatus> status_seen_;  // bond status the mass split of estimate_ knows
  std::vector<std::uint32_t> touched_;   // particles whose split a state change moved (scratch)
  double dt_ = 0.0;
  double time_ = 0.0;
  std::uint64_t steps_ = 0;
  std::uint64_t neighbor_builds_ = 0;
};

}  // namespace aerobpm
