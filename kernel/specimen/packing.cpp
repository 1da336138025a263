#include "kernel/specimen/packing.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <cstdio>
#include <cstdlib>

#include "kernel/cell_grid.hpp"
#include "kernel/specimen/cylinder.hpp"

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

// One Jacobi sweep: all shifts are computed from the same positions into a buffer (no order dependence, so
// any thread count gives the same bits), then applied, the wall acting as a hard constraint.
double sweep(std::vector<Vec3>& x, std::vector<Vec3>& shift, std::vector<Vec3>& vel, double mu, const PackingProblem& p, const CellGrid& grid,
             const CylinderShape& domain, bool apply) {
  const std::int64_t n = static_cast<std::int64_t>(x.size());
  double worst = 0.0;
#pragma omp parallel for schedule(static) reduction(max : worst)
  for (std::int64_t i = 0; i < n; ++i)
    worst = std::max(worst, overlap_shift(x, static_cast<std::uint32_t>(i), p.radius, grid, shift[i]));
  if (!apply || worst <= p.overlap_tolerance * p.radius) return worst;
  const double cap = p.radius;  // the first sweeps see deep random overlaps: limit the step to half a diameter
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < n; ++i) {
    Vec3 s = p.relaxation * shift[i] + mu * vel[i];
    const double len = s.norm();
    if (len > cap) s *= cap / len;
    const Vec3 old = x[i];
    x[i] = project_into(domain, p.wall_radius, x[i] + s);
    vel[i] = x[i] - old;
  }
  return worst;
}

void check(const PackingProblem& p) {
  if (!(p.radius > 0.0) || !(p.wall_radius > 0.0) || p.wall_radius > p.radius)
    throw std::invalid_argument("pack_spheres: need 0 < wall_radius <= radius");
  if (!(2.0 * p.wall_radius < std::min(2.0 * p.container.radius, p.container.length)))
    throw std::invalid_argument("pack_spheres: the spheres do not fit into the cylinder");
  if (!(p.relaxation > 0.0 && p.relaxation <= 1.0))
    throw std::invalid_argument("pack_spheres: relaxation must be in (0, 1]");
  if (!(p.overlap_tolerance > 0.0)) throw std::invalid_argument("pack_spheres: overlap tolerance must be > 0");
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
    x.push_back(cylinder_point(d, a, u * d.radius, v * d.radius));
  }
  return x;
}

double largest_overlap(std::span<const Vec3> x, double radius, CellGrid& grid) {
  grid.build(x, 2.0 * radius);
  const std::int64_t n = static_cast<std::int64_t>(x.size());
  double worst = 0.0;
#pragma omp parallel for schedule(static) reduction(max : worst)
  for (std::int64_t i = 0; i < n; ++i) {
    Vec3 unused;
    worst = std::max(worst, overlap_shift(x, static_cast<std::uint32_t>(i), radius, grid, unused));
  }
  return worst;
}

PackingResult pack_spheres(const PackingProblem& p) {
  check(p);
  PackingResult r;
  r.position = random_centres(p.container, p.wall_radius, p.count, p.seed);
  const CylinderShape domain = centre_domain(p.container, p.wall_radius);
  std::vector<Vec3> shift(p.count);
  CellGrid grid;
  double worst = 0.0, prev = 1e300;
  std::vector<Vec3> vel(p.count, Vec3::Zero());
  const double mu0 = getenv("MU") ? atof(getenv("MU")) : 0.0;
  for (r.iterations = 1;; ++r.iterations) {
    grid.build(r.position, 2.0 * p.radius);
    const bool last = r.iterations >= p.max_iterations;
    worst = sweep(r.position, shift, vel, mu0, p, grid, domain, !last);
    if (getenv("VERBOSE") && r.iterations % 50 == 0) fprintf(stderr, "%d %g\n", r.iterations, worst / p.radius);
    if (worst <= p.overlap_tolerance * p.radius || last) break;
  }
  r.max_overlap = worst / p.radius;
  r.converged = worst <= p.overlap_tolerance * p.radius;
  return r;
}

}  // namespace aerobpm
