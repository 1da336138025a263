#include "specimen/packing.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <limits>
#include <stdexcept>

#include "kernel/cell_grid.hpp"
#include "kernel/parallel.hpp"
#include "specimen/cylinder.hpp"

namespace aerobpm {

namespace {

// 53 random bits -> [0, 1). Unlike std::uniform_real_distribution this is the same on every standard library.
double unit_random(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

// Sum of the half-overlap shifts of sphere i away from its overlapping neighbours; returns its largest overlap.
double overlap_shift(std::span<const Vec3> x, std::uint32_t i, double radius, const CellGrid& grid, Vec3& shift) {
  const double contact = 2.0 * radius;
  double worst = 0.0;
  Vec3 sum = Vec3::Zero();
  grid.for_each_near(x[i], [&](std::uint32_t j) {
    if (j == i) return;
    const Vec3 d = x[i] - x[j];
    const double d2 = d.squaredNorm();
    if (d2 >= contact * contact) return;
    const double dist = std::sqrt(d2);
    const double overlap = contact - dist;
    worst = std::max(worst, overlap);
    // Coincident centres have no direction: separate them along x, the lower index to the negative side.
    const Vec3 n = dist > 1e-12 * radius ? Vec3(d / dist) : Vec3(i < j ? -1.0 : 1.0, 0.0, 0.0);
    sum += (0.5 * overlap) * n;
  });
  shift = sum;
  return worst;
}

// Shifts of every sphere, all computed from the same positions into a buffer (no order dependence, so any thread
// count gives the same bits); returns the largest pair overlap.
double measure(std::span<const Vec3> x, double radius, const CellGrid& grid, std::vector<Vec3>& shift) {
  const std::int64_t n = static_cast<std::int64_t>(x.size());
  const bool parallel = x.size() >= kParallelThreshold;
  double worst = 0.0;
#pragma omp parallel for schedule(static) reduction(max : worst) if (parallel)
  for (std::int64_t i = 0; i < n; ++i)
    worst = std::max(worst, overlap_shift(x, static_cast<std::uint32_t>(i), radius, grid, shift[i]));
  return worst;
}

// How the mantle treats a centre that a move carries through it. The end faces always absorb: on a flat face the
// overlaps within the wall layer push along the face, not outward, so they do not lock the layer (see pack_spheres).
enum class Mantle { absorbing, mirroring };

// Moves every sphere by its relaxed shift plus the heavy-ball momentum of its last move. Plain Jacobi shifts
// converge slowly near a jammed network (thousands of sweeps at packing fraction 0.6); the momentum term cuts
// that to a few hundred. The wall is a hard constraint: a centre that leaves its domain is put back onto it,
// which is the shift along the wall force by the wall overlap; with a mirroring mantle a centre that overshoots
// the mantle is first mirrored back inside by its overshoot.
void move(std::vector<Vec3>& x, std::vector<Vec3>& last_move, const std::vector<Vec3>& shift,
          const PackingProblem& p, const CylinderShape& domain, Mantle mantle) {
  const std::int64_t n = static_cast<std::int64_t>(x.size());
  const bool parallel = x.size() >= kParallelThreshold;
  const double cap = p.radius;  // the first sweeps see deep random overlaps: limit a step to half a diameter
#pragma omp parallel for schedule(static) if (parallel)
  for (std::int64_t i = 0; i < n; ++i) {
    Vec3 s = p.relaxation * shift[i] + p.momentum * last_move[i];
    const double len = s.norm();
    if (len > cap) s *= cap / len;
    const Vec3 target = x[i] + s;
    const Vec3 inside = mantle == Mantle::mirroring ? mirror_through_mantle(domain, target) : target;
    const Vec3 moved = project_into(domain, p.wall_radius, inside);
    last_move[i] = moved - x[i];
    x[i] = moved;
  }
}

// Detects a stalled relaxation: the summed squared shifts (the overlap energy, summed serially so the value does
// not depend on the thread count) have not dropped by 1 % within `window` sweeps.
struct StallWatch {
  int window;
  double best = std::numeric_limits<double>::infinity();
  int since = 0;
  bool stalled(const std::vector<Vec3>& shift) {
    double e = 0.0;
    for (const auto& s : shift) e += s.squaredNorm();
    if (e < 0.99 * best) {
      best = e, since = 0;
      return false;
    }
    if (++since < window) return false;
    best = std::numeric_limits<double>::infinity(), since = 0;
    return true;
  }
};

// In a narrow cylinder a few overlapping spheres can jam as an arch between two points of the wall, a static
// equilibrium no shift resolves. A small random displacement of the overlapping spheres (seeded, serial, so
// still deterministic) breaks such arches; the momentum restarts from zero.
void shake(std::vector<Vec3>& x, const std::vector<Vec3>& shift, std::vector<Vec3>& last_move,
           const PackingProblem& p, const CylinderShape& domain, std::mt19937_64& rng) {
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (shift[i].squaredNorm() == 0.0) continue;
    const Vec3 d(2.0 * unit_random(rng) - 1.0, 2.0 * unit_random(rng) - 1.0, 2.0 * unit_random(rng) - 1.0);
    x[i] = project_into(domain, p.wall_radius, x[i] + (p.shake * p.radius) * d);
  }
  std::fill(last_move.begin(), last_move.end(), Vec3::Zero());
}

void check(const PackingProblem& p) {
  if (!(p.radius > 0.0) || !(p.wall_radius > 0.0) || p.wall_radius > p.radius)
    throw std::invalid_argument("pack_spheres: need 0 < wall_radius <= radius");
  if (!(2.0 * p.wall_radius < std::min(p.container.diameter, p.container.length)))
    throw std::invalid_argument("pack_spheres: the spheres do not fit into the cylinder");
  if (!(p.relaxation > 0.0 && p.relaxation <= 1.0))
    throw std::invalid_argument("pack_spheres: relaxation must be in (0, 1]");
  if (!(p.momentum >= 0.0 && p.momentum < 1.0))
    throw std::invalid_argument("pack_spheres: momentum must be in [0, 1)");
  if (p.stall_window < 1 || !(p.shake >= 0.0)) throw std::invalid_argument("pack_spheres: bad stall settings");
  if (!(p.overlap_tolerance > 0.0)) throw std::invalid_argument("pack_spheres: overlap tolerance must be > 0");
}

// The force-biased loop from the seeded random placement: one shift per sweep until the largest overlap is below
// the tolerance or max_iterations sweeps are done.
PackingResult relax(const PackingProblem& p, Mantle mantle) {
  PackingResult r;
  r.position = random_centres(p.container, p.wall_radius, p.count, p.seed);
  const CylinderShape domain = centre_domain(p.container, p.wall_radius);
  std::vector<Vec3> shift(p.count), last_move(p.count, Vec3::Zero());
  CellGrid grid;
  StallWatch stall{p.stall_window};
  std::mt19937_64 shake_rng(p.seed ^ 0x9e3779b97f4a7c15ULL);  // its own stream: placement stays unchanged
  const double tolerance = p.overlap_tolerance * p.radius;
  for (r.iterations = 1;; ++r.iterations) {
    grid.build(r.position, 2.0 * p.radius);
    const double worst = measure(r.position, p.radius, grid, shift);
    r.max_overlap = worst / p.radius;
    r.converged = worst <= tolerance;
    // The result is the last measured state, so its reported overlap is exact.
    if (r.converged || r.iterations >= p.max_iterations) break;
    if (stall.stalled(shift)) {
      shake(r.position, shift, last_move, p, domain, shake_rng);
      ++r.shakes;
      continue;
    }
    move(r.position, last_move, shift, p, domain, mantle);
  }
  return r;
}

}  // namespace

std::vector<Vec3> random_centres(const CylinderShape& container, double wall_radius, std::size_t count,
                                 std::uint64_t seed) {
  const CylinderShape d = centre_domain(container, wall_radius);
  std::mt19937_64 rng(seed);
  std::vector<Vec3> x;
  x.reserve(count);
  while (x.size() < count) {
    // Rejection from the enclosing square keeps the disk uniform without trigonometry.
    const double u = 2.0 * unit_random(rng) - 1.0, v = 2.0 * unit_random(rng) - 1.0;
    const double a = wall_radius + d.length * unit_random(rng);
    if (u * u + v * v > 1.0) continue;
    x.push_back(cylinder_point(d, a, u * d.radius(), v * d.radius()));
  }
  return x;
}

double largest_overlap(std::span<const Vec3> x, double radius, CellGrid& grid) {
  grid.build(x, 2.0 * radius);
  std::vector<Vec3> unused(x.size());
  return measure(x, radius, grid, unused);
}

PackingResult pack_spheres(const PackingProblem& p) {
  check(p);
  PackingResult first = relax(p, Mantle::absorbing);
  if (first.converged) return first;
  // Why the absorbing pass can fail in narrow cylinders (measured in docs/specimen.md, "Why coarse packings
  // jammed"): a centre put onto the mantle never leaves it, since every pair shift of a sphere there points
  // outward (its neighbours lie on or inside the same curved surface) and the projection cancels that part. The
  // deep overlaps of the first sweeps press spheres onto the mantle until it holds about its densest monolayer,
  // free of overlaps only if almost perfectly ordered, which tangential shifts rarely reach. A mirroring mantle
  // leaves the spheres pressed outward at different depths below it, so a neighbour further out can push one
  // inward and the wall layer sheds its excess into the interior. Starting it only after the absorbing pass has
  // failed keeps every packing that converged before bit for bit unchanged.
  PackingResult second = relax(p, Mantle::mirroring);
  second.iterations += first.iterations;
  second.shakes += first.shakes;
  second.passes = 2;
  return second;
}

}  // namespace aerobpm
