#pragma once
// The search of step 2 behind one interface: a method, the box of the bounds, a budget, and an objective that can
// compute a batch of points at once (spread over the ranks, or side by side on the threads). The methods are
// maintained libraries' own: pagmo2's CMA-ES, xNES, SADE and PSO (population methods: each generation's points
// are known before any of their costs, and are computed as one batch), pagmo2's compass search and NLopt's SBPLX,
// BOBYQA, CRS2 and MLSL (one point at a time). Nelder-Mead, the paper's method, runs in calibration.cpp with its
// restarts and its own batches ahead.
// Every method but Nelder-Mead searches the unit cube that map_to_box (global_design.hpp) maps onto the box: on a
// log scale along the law's parameters that span decades, so that a step means the same factor everywhere.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "calibrate/search_api.hpp"

namespace aerobpm {

enum class SearchMethod { nelder_mead, cmaes, xnes, sade, pso, compass_search, sbplx, bobyqa, crs2, mlsl };
AEROBPM_SEARCH_API std::string_view method_name(SearchMethod m);   // the config's name
AEROBPM_SEARCH_API std::string_view method_title(SearchMethod m);  // in words, with its library
AEROBPM_SEARCH_API std::optional<SearchMethod> method_from_name(std::string_view name);
AEROBPM_SEARCH_API std::string method_names();  // every name, for messages and --help
// Methods that evaluate a population per generation, computed as one batch.
AEROBPM_SEARCH_API bool population_method(SearchMethod m);

// An NLopt result code (nlopt::result) in words, the stop reason of a report.
AEROBPM_SEARCH_API std::string_view nlopt_stop_reason(int result);

// What a method sees of the calibration.
class AEROBPM_SEARCH_API SearchObjective {
 public:
  virtual ~SearchObjective() = default;
  virtual double cost(const std::vector<double>& x) = 0;  // the cost at x (a point of the box)
  // Points the method will ask for next, computed at once; a point never asked for costs time only.
  virtual void ahead(const std::vector<std::vector<double>>& xs) = 0;
  virtual int evaluations() const = 0;  // cost() calls so far
};

struct SearchSpec {
  SearchMethod method = SearchMethod::cmaes;
  std::vector<double> lower, upper;
  int max_evaluations = 0;  // the objective's count at which the search stops
  // Stops: the population's (or the simplex's) costs within ftol_abs (the noise threshold; 0: not used), the
  // budget, and for the methods of one point at a time a step below xtol (relative for NLopt's, in the unit cube
  // for compass search).
  double ftol_rel = 1e-4, ftol_abs = 0.0, xtol = 1e-4;
  double initial_step = 0.05;  // the unit cube's step for the local methods
  // Population methods: the generation's size (at least 5). The first generation is x0 and a Latin hypercube
  // (seed): within sigma0 of x0 (a fraction of the unit cube's side) for CMA-ES and xNES, whose first spread is
  // sigma0 too; over the whole box for SADE and PSO.
  int population = 8;
  double sigma0 = 0.3;
  std::uint64_t seed = 1;
};

struct SearchResult {
  std::vector<double> x;  // the best point evaluated
  double cost = 0.0;
  int generations = 0;
  std::string stop_reason;
};

// A method other than Nelder-Mead from x0 (a point of the box).
AEROBPM_SEARCH_API SearchResult search(SearchObjective& objective, const std::vector<double>& x0,
                                       const SearchSpec& spec);

}  // namespace aerobpm
