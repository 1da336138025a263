#pragma once
// A load/unload curve: stress against strain for each branch (SI inside: stress in Pa), with the standard
// deviation over the averaged specimens. Written as CSV with columns strain, stress_MPa, stress_std_MPa, branch.
#include <string>
#include <tuple>
#include <vector>

namespace aerobpm {

struct CurveBranch {
  std::vector<double> strain, stress, stress_std;
  std::size_t size() const { return strain.size(); }
  bool empty() const { return strain.empty(); }
  void push(double e, double s, double sd = 0.0) { strain.push_back(e), stress.push_back(s), stress_std.push_back(sd); }
};

struct Curve {
  CurveBranch load, unload;
};

// Their fields, to pass them between ranks (kernel/wire.hpp).
inline auto wire_fields(CurveBranch& b) { return std::tie(b.strain, b.stress, b.stress_std); }
inline auto wire_fields(Curve& c) { return std::tie(c.load, c.unload); }

// Mean and standard deviation (over curves) at every strain point; the curves must share the strain grid of the
// loading branch; unloading branches are cut to the shortest (the force is zero beyond their residual strain).
Curve average_curves(const std::vector<Curve>& curves);

// Column names and the factors from SI to the CSV's units: strain / stress for compression (default),
// displacement / force for bending.
struct CurveColumns {
  std::string x = "strain", y = "stress_MPa", y_std = "stress_std_MPa";
  double x_scale = 1.0, y_scale = 1e-6;
};

// CSV text with a comment header (lines starting with '#').
std::string curve_csv(const Curve& c, const std::vector<std::string>& header, const CurveColumns& columns = {});

// Accumulates a force signal over a fixed strain grid: each step adds force * |d strain| to the grid interval
// centred on the nearest grid point, so a point is the average over its interval, not an instantaneous sample.
class StrainGridAverager {
 public:
  explicit StrainGridAverager(double spacing) : spacing_(spacing) {}
  void add(double strain_from, double strain_to, double value);
  // Grid points that received data, in the order of travel (ascending for loading, descending for unloading).
  CurveBranch branch(bool descending) const;

 private:
  double spacing_;
  std::vector<double> weighted_, weight_;  // per grid index
};

}  // namespace aerobpm
