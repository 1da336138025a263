#include "kernel/row_sum_bound.hpp"

#include <algorithm>
#include <cmath>

namespace aerobpm {

namespace {
using Mat3 = Eigen::Matrix3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Block = Eigen::Matrix<double, 6, 6>;
using Symmetric = AssembledStiffness::Symmetric;

void add_outer(Symmetric& m, double c, const Vec3& n) {  // m += c n n^T
  m.s[0] += c * n.x() * n.x(), m.s[1] += c * n.y() * n.y(), m.s[2] += c * n.z() * n.z();
  m.s[3] += c * n.x() * n.y(), m.s[4] += c * n.x() * n.z(), m.s[5] += c * n.y() * n.z();
}

Mat3 dense(const Symmetric& m) {
  Mat3 d;
  d << m.s[0] + m.iso, m.s[3], m.s[4], m.s[3], m.s[1] + m.iso, m.s[5], m.s[4], m.s[5], m.s[2] + m.iso;
  return d;
}

Mat3 cross_matrix(const Vec3& n) {  // N with N v = n x v
  Mat3 m;
  m << 0.0, -n.z(), n.y(), n.z(), 0.0, -n.x(), -n.y(), n.x(), 0.0;
  return m;
}

// |S| v entry by entry.
Vec3 abs_times(const Symmetric& m, const Vec3& v) {
  const double xx = std::abs(m.s[0] + m.iso), yy = std::abs(m.s[1] + m.iso), zz = std::abs(m.s[2] + m.iso);
  const double xy = std::abs(m.s[3]), xz = std::abs(m.s[4]), yz = std::abs(m.s[5]);
  return {xx * v.x() + xy * v.y() + xz * v.z(), xy * v.x() + yy * v.y() + yz * v.z(),
          xz * v.x() + yz * v.y() + zz * v.z()};
}

// |c0 I + c1 n n^T| v.
Vec3 abs_times(const Vec3& n, double c0, double c1, const Vec3& v) {
  Symmetric m;
  m.iso = c0;
  add_outer(m, c1, n);
  return abs_times(m, v);
}

// |[a]x| v for the cross-product matrix of a (a given as |a|).
Vec3 abs_cross(const Vec3& a, const Vec3& v) {
  return {a.z() * v.y() + a.y() * v.z(), a.z() * v.x() + a.x() * v.z(), a.y() * v.x() + a.x() * v.y()};
}

Block dense(const AssembledStiffness::Diagonal& d) {
  Block b;
  b.topLeftCorner<3, 3>() = dense(d.uu);
  b.topRightCorner<3, 3>() = -cross_matrix(d.v);
  b.bottomLeftCorner<3, 3>() = cross_matrix(d.v);
  b.bottomRightCorner<3, 3>() = dense(d.tt);
  return b;
}

// The i-row, j-column block of one coupling (the j-row, i-column block is its transpose).
Block off_diagonal(const AssembledStiffness::Coupling& c) {
  const Mat3 nn = c.n * c.n.transpose(), plane = Mat3::Identity() - nn, cross = cross_matrix(c.n);
  Block b;
  b.topLeftCorner<3, 3>() = -(c.axial * nn + c.shear * plane);
  b.topRightCorner<3, 3>() = (-c.shear * c.lever_j) * cross;
  b.bottomLeftCorner<3, 3>() = (-c.shear * c.lever_i) * cross;
  b.bottomRightCorner<3, 3>() = (c.shear * c.lever_i * c.lever_j - c.bending) * plane - c.torsion * nn;
  return b;
}
}  // namespace

void AssembledStiffness::add_end(const Coupling& c, const Vec3& e, double lever, Diagonal& d) const {
  add_outer(d.uu, c.axial - c.shear, e);
  d.uu.iso += c.shear;
  d.v += (c.shear * lever) * e;
  const double turn = c.shear * lever * lever + c.bending;
  add_outer(d.tt, c.torsion - turn, e);
  d.tt.iso += turn;
}

void AssembledStiffness::reset(std::size_t particles, std::size_t couplings) {
  diagonal_.assign(particles, Diagonal{});
  couplings_.clear();
  couplings_.reserve(couplings);
}

void AssembledStiffness::couple(const Coupling& c) {
  add_end(c, c.n, c.lever_i, diagonal_[c.i]);
  if (c.j == c.i) return;  // a wall contact: the wall does not move, only the particle's own block
  add_end(c, -c.n, c.lever_j, diagonal_[c.j]);
  couplings_.push_back(c);
}

namespace {
// Calls f(coupling with the Hertz and Mindlin stiffnesses, reduced mass) for every touching pair and wall
// contact. A wall contact has j = i, its shear point against the wall normal and the particle's mass.
template <class F>
void for_each_contact(const Scene& s, const ContactState& contacts, F&& f) {
  const Particles& p = s.particles;
  if (contacts.pairs) {
    const PairList& pl = *contacts.pairs;
    for (std::size_t q = 0; q < pl.size(); ++q) {
      const double kn = contacts.pair_slots->stiffness[q];
      if (!(kn > 0.0)) continue;
      const std::uint32_t i = pl.first[q], j = pl.second[q];
      const double kt =
          kn * tangential_stiffness_ratio(p.youngs_modulus[i], p.poisson[i], p.youngs_modulus[j], p.poisson[j]);
      const Vec3 d = p.position[j] - p.position[i];
      const double dist = d.norm(), half_overlap = 0.5 * (p.radius[i] + p.radius[j] - dist);
      // Levers from each centre to the contact point, as the kernel's.
      f(AssembledStiffness::Coupling{i, j, d / dist, kn, kt, 0.0, 0.0, p.radius[i] - half_overlap,
                                     p.radius[j] - half_overlap},
        p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j]));
    }
  }
  if (contacts.wall_pairs) {
    const WallPairList& wl = *contacts.wall_pairs;
    for (std::size_t q = 0; q < wl.size(); ++q) {
      const double kn = contacts.wall_slots->stiffness[q];
      if (!(kn > 0.0)) continue;
      const std::uint32_t i = wl.particle[q];
      const Wall& w = s.walls[wl.wall[q]];
      const double kt = kn * tangential_stiffness_ratio(p.youngs_modulus[i], p.poisson[i], w.youngs_modulus, w.poisson);
      const WallGeometry g = wall_geometry(w, p.position[i]);
      const double lever = 0.5 * (p.radius[i] + g.distance);  // r - overlap / 2, as the kernel's
      f(AssembledStiffness::Coupling{i, i, -g.normal, kn, kt, 0.0, 0.0, lever, 0.0}, p.mass[i]);
    }
  }
}
}  // namespace

void AssembledStiffness::assemble(const Scene& s, const BondStiffness& k, const std::array<double, 3>& ratio,
                                  const ContactState& contacts) {
  const Particles& p = s.particles;
  const Bonds& b = s.bonds;
  reset(p.size(), b.size() + (contacts.pairs ? contacts.pairs->size() : 0));
  for (std::size_t q = 0; q < b.size(); ++q) {
    const BondStatus st = b.status[q];
    if (st == BondStatus::broken) continue;
    const std::uint32_t i = b.first[q], j = b.second[q];
    const Vec3 d = p.position[j] - p.position[i];
    const double len = d.norm();
    // The kernel's shear acts at the current centre (lever |d| / 2); L0 / 2 as the element bound, if longer.
    const double h = 0.5 * std::max(len, b.length0[q]);
    couple({i, j, d / len, ratio[static_cast<int>(st)] * k.normal[q], k.shear[q], k.bending[q], k.torsion[q], h, h});
  }
  for_each_contact(s, contacts, [&](const Coupling& c, double) { couple(c); });
}

void AssembledStiffness::assemble_damping(const Scene& s, const ContactState& contacts) {
  const double eta = s.contact_law.damping;
  reset(s.particles.size(), contacts.pairs ? contacts.pairs->size() : 0);
  for_each_contact(s, contacts, [&](Coupling c, double mass) {
    c.axial = eta * std::sqrt(c.axial * mass), c.shear = eta * std::sqrt(c.shear * mass);  // c = eta sqrt(k m*)
    couple(c);
  });
}

void AssembledStiffness::multiply(std::span<const double> z, std::span<double> y, bool absolute) const {
  auto at = [](std::span<const double> v, std::uint32_t i) { return Eigen::Map<const Vec6>(v.data() + kDofs * i); };
  auto out = [&](std::uint32_t i) { return Eigen::Map<Vec6>(y.data() + kDofs * i); };
  // Serial, in interaction order: the sums do not depend on the thread count.
  if (!absolute) {
    for (std::uint32_t i = 0; i < diagonal_.size(); ++i) out(i) = dense(diagonal_[i]) * at(z, i);
    for (const Coupling& c : couplings_) {
      const Block o = off_diagonal(c);
      out(c.i) += o * at(z, c.j);
      out(c.j) += o.transpose() * at(z, c.i);
    }
    return;
  }
  for (std::uint32_t i = 0; i < diagonal_.size(); ++i) {
    const Diagonal& d = diagonal_[i];
    const auto zi = at(z, i);
    const Vec3 u = zi.head<3>(), t = zi.tail<3>(), v = d.v.cwiseAbs();
    auto yi = out(i);
    yi.head<3>() = abs_times(d.uu, u) + abs_cross(v, t);
    yi.tail<3>() = abs_cross(v, u) + abs_times(d.tt, t);
  }
  // The absolute off-diagonal block term by term (the entries of off_diagonal): |a n n^T + s P| between the
  // translations, s h |N| across, |(s h_i h_j - b) P - t n n^T| between the rotations.
  for (const Coupling& c : couplings_) {
    const double tt0 = c.shear * c.lever_i * c.lever_j - c.bending;
    const Vec3 an = c.n.cwiseAbs();
    const double si = c.shear * c.lever_i, sj = c.shear * c.lever_j;
    const auto zi = at(z, c.i), zj = at(z, c.j);
    const Vec3 ui = zi.head<3>(), ti = zi.tail<3>(), uj = zj.head<3>(), tj = zj.tail<3>();
    auto yi = out(c.i);
    auto yj = out(c.j);
    yi.head<3>() += abs_times(c.n, c.shear, c.axial - c.shear, uj) + sj * abs_cross(an, tj);
    yi.tail<3>() += si * abs_cross(an, uj) + abs_times(c.n, tt0, -(tt0 + c.torsion), tj);
    yj.head<3>() += abs_times(c.n, c.shear, c.axial - c.shear, ui) + si * abs_cross(an, ti);
    yj.tail<3>() += sj * abs_cross(an, ui) + abs_times(c.n, tt0, -(tt0 + c.torsion), ti);
  }
}

double damped_step_bound(double eigenvalue, double damping) {
  if (!(eigenvalue > 0.0)) return damping > 0.0 ? 2.0 / damping : std::numeric_limits<double>::infinity();
  if (damping == 0.0) return 2.0 / std::sqrt(eigenvalue);
  return 4.0 / (damping + std::sqrt(damping * damping + 4.0 * eigenvalue));
}

double local_damping_amplification(const Scene& s) {
  return s.effects.damping ? 1.0 + s.solver.local_damping : 1.0;
}

namespace {
// Row r's share of the bounds: its eigenvalue bound k_r and its damped step.
void offer_row(RowWeights& w, const std::vector<double>& mass, double amplification, std::size_t r) {
  const double scale = 1.0 / (mass[r] * w.weight[r]);
  const double k = w.row[r] * scale;
  w.eigenvalue = std::max(w.eigenvalue, k);
  double step = damped_step_bound(amplification * k, w.damping.empty() ? 0.0 : w.damping[r] * scale);
  if (!std::isfinite(k) || std::isnan(step)) step = 0.0;  // a broken row must not let the step grow
  if (step < w.step) w.step = step, w.worst = r;
}

void find_largest(RowWeights& w, const std::vector<double>& mass, double amplification) {
  w.eigenvalue = 0.0, w.step = std::numeric_limits<double>::infinity(), w.worst = 0;
  for (std::size_t r = 0; r < w.row.size(); ++r) offer_row(w, mass, amplification, r);
}

void take_smaller(RowSumBound& b) {
  // Each weighting bounds the same eigenvalues: the larger step is as safe as the smaller.
  const bool refined = !b.refined.row.empty() && b.refined.step > b.gershgorin.step;
  b.step = refined ? b.refined.step : b.gershgorin.step;
  b.worst = refined ? b.refined.worst : b.gershgorin.worst;
  b.eigenvalue = b.refined.row.empty() ? b.gershgorin.eigenvalue
                                       : std::min(b.gershgorin.eigenvalue, b.refined.eigenvalue);
}

void raise_rows(RowWeights& w, const std::vector<double>& mass, double amplification, std::uint32_t i,
                std::uint32_t j, const Vec3& n, double stiffness) {
  const double* zi = w.weight.data() + kDofs * i;
  const double* zj = w.weight.data() + kDofs * j;
  double reach = 0.0;  // |b|^T z over both ends' translations
  for (int c = 0; c < 3; ++c) reach += std::abs(n[c]) * (zi[c] + zj[c]);
  for (const std::uint32_t e : {i, j})
    for (int c = 0; c < 3; ++c) {
      const std::size_t r = kDofs * e + c;
      w.row[r] += stiffness * reach * std::abs(n[c]);
      offer_row(w, mass, amplification, r);
    }
}
}  // namespace

RowSumBound row_sum_bound(const Scene& s, const BondStiffness& k, const std::array<double, 3>& ratio,
                          const ContactState& contacts, int power_steps) {
  AssembledStiffness work;
  RowSumBound b;
  row_sum_bound(s, k, ratio, contacts, power_steps, work, b);
  return b;
}

void row_sum_bound(const Scene& s, const BondStiffness& k, const std::array<double, 3>& ratio,
                   const ContactState& contacts, int power_steps, AssembledStiffness& stiffness, RowSumBound& b) {
  stiffness.assemble(s, k, ratio, contacts);
  const Particles& p = s.particles;
  const std::size_t n = stiffness.dofs();
  b.mass.resize(n);
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t c = 0; c < 3; ++c) b.mass[kDofs * i + c] = p.mass[i], b.mass[kDofs * i + 3 + c] = p.inertia[i];
  RowWeights& g = b.gershgorin;
  g.weight.resize(n), g.row.resize(n);
  for (std::size_t r = 0; r < n; ++r) g.weight[r] = 1.0 / std::sqrt(b.mass[r]);
  stiffness.multiply(g.weight, g.row, true);
  RowWeights& f = b.refined;
  f.weight.clear(), f.row.clear();
  for (int step = 0; step < power_steps; ++step) {
    // z <- M^-1 |K| z, scaled so that its largest entry is 1 (the bound does not depend on the scale). A row
    // without any coupling has row_r = 0 and may keep any positive weight. The new weights are formed from the
    // previous rows before those are overwritten (in place: z and row are per entry).
    const std::vector<double>& last = step == 0 ? g.row : f.row;
    double top = 0.0;
    for (std::size_t r = 0; r < n; ++r) top = std::max(top, last[r] / b.mass[r]);
    if (!(top > 0.0)) break;
    f.weight.resize(n);
    for (std::size_t r = 0; r < n; ++r) {
      const double w = last[r] / b.mass[r] / top;
      f.weight[r] = w > 0.0 ? w : 1.0;
    }
    f.row.resize(n);
    stiffness.multiply(f.weight, f.row, true);
  }
  // The dampers' rows for both weightings (the same workspace: the stiffness is not needed any more).
  g.damping.clear(), f.damping.clear();
  b.damping_rate = 0.0;
  if (s.contact_law.damping > 0.0 && (contacts.pairs || contacts.wall_pairs)) {
    stiffness.assemble_damping(s, contacts);
    for (RowWeights* w : {&g, &f}) {
      if (w->row.empty()) continue;
      w->damping.resize(n);
      stiffness.multiply(w->weight, w->damping, true);
    }
    for (std::size_t r = 0; r < n; ++r) b.damping_rate = std::max(b.damping_rate, g.damping[r] / (b.mass[r] * g.weight[r]));
  }
  b.amplification = local_damping_amplification(s);
  find_largest(g, b.mass, b.amplification);
  if (!f.row.empty()) find_largest(f, b.mass, b.amplification);
  take_smaller(b);
}

double raise_for_bond(RowSumBound& b, const Scene& s, const BondStiffness& k, std::size_t q, double change) {
  const Particles& p = s.particles;
  const std::uint32_t i = s.bonds.first[q], j = s.bonds.second[q];
  const Vec3 n = (p.position[j] - p.position[i]).normalized();
  const double stiffness = std::abs(change) * k.normal[q];
  raise_rows(b.gershgorin, b.mass, b.amplification, i, j, n, stiffness);
  if (!b.refined.row.empty()) raise_rows(b.refined, b.mass, b.amplification, i, j, n, stiffness);
  take_smaller(b);
  return b.step;
}

}  // namespace aerobpm
