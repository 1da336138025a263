#include "calibrate/optimizer.hpp"

#include <fmt/format.h>
#include <nlopt.hpp>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/algorithms/compass_search.hpp>
#include <pagmo/algorithms/pso_gen.hpp>
#include <pagmo/algorithms/sade.hpp>
#include <pagmo/algorithms/xnes.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>

#include <algorithm>
#include <array>
#include <exception>
#include <limits>
#include <stdexcept>
#include <utility>

#include "calibrate/global_design.hpp"
#include "calibrate/nlopt_call.hpp"

namespace aerobpm {

namespace {
struct MethodName {
  SearchMethod method;
  std::string_view name, title;
};
constexpr std::array<MethodName, 10> kMethods{{
    {SearchMethod::nelder_mead, "nelder_mead", "Nelder-Mead simplex (NLopt)"},
    {SearchMethod::cmaes, "cmaes", "CMA-ES (pagmo2)"},
    {SearchMethod::xnes, "xnes", "xNES (pagmo2)"},
    {SearchMethod::sade, "sade", "self-adaptive differential evolution (pagmo2)"},
    {SearchMethod::pso, "pso", "generational particle swarm (pagmo2)"},
    {SearchMethod::compass_search, "compass_search", "compass search (pagmo2)"},
    {SearchMethod::sbplx, "sbplx", "Subplex (NLopt)"},
    {SearchMethod::bobyqa, "bobyqa", "BOBYQA (NLopt)"},
    {SearchMethod::crs2, "crs2", "controlled random search (NLopt CRS2)"},
    {SearchMethod::mlsl, "mlsl", "multi-level single linkage with Subplex (NLopt)"},
}};

// The unit cube the methods search, and the box of the bounds.
struct UnitCube {
  std::vector<double> lower, upper;
  std::vector<double> to_box(const std::vector<double>& u) const { return map_to_box(u, lower, upper); }
  std::vector<double> to_unit(const std::vector<double>& x) const { return map_from_box(x, lower, upper); }
};

// The calibration's cost as a pagmo problem on the unit cube. With `record` set it computes nothing: it notes the
// points asked for and answers the largest cost, so that a copy of a method run on it shows which points the
// method's next generation holds (they are drawn before any of their costs is known). Beyond the budget it
// answers the largest cost too (compass search may ask for a point or two more than its max_fevals).
struct CostProblem {
  SearchObjective* objective = nullptr;
  const UnitCube* cube = nullptr;
  std::vector<pagmo::vector_double>* record = nullptr;
  std::size_t dimension = 0;
  int max_evaluations = std::numeric_limits<int>::max();

  pagmo::vector_double fitness(const pagmo::vector_double& u) const {
    if (record) record->push_back(u);
    if (record || objective->evaluations() >= max_evaluations) return {std::numeric_limits<double>::max()};
    return {objective->cost(cube->to_box(u))};
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {pagmo::vector_double(dimension, 0.0), pagmo::vector_double(dimension, 1.0)};
  }
};

// The points the next generation of `method` will evaluate, from a copy of it run on a recording problem.
template <class Method>
std::vector<std::vector<double>> next_generation(const Method& method, const pagmo::population& pop,
                                                 const UnitCube& cube) {
  std::vector<pagmo::vector_double> record;
  pagmo::population dry(pagmo::problem(CostProblem{nullptr, &cube, &record, cube.lower.size()}), 0u, 0u);
  for (std::size_t i = 0; i < pop.size(); ++i) dry.push_back(pop.get_x()[i], pop.get_f()[i]);
  Method copy = method;
  copy.evolve(dry);
  std::vector<std::vector<double>> xs;
  for (const auto& u : record) xs.push_back(cube.to_box(u));
  return xs;
}

// The first generation: x0 and a Latin hypercube, over the box for SADE and PSO, within sigma0 of x0 (in the
// cube) for CMA-ES and xNES, which centre their distribution on its best point. Its points must differ: pagmo's
// methods stop at once on a generation whose costs are all the same.
std::vector<std::vector<double>> first_generation(const std::vector<double>& x0, const UnitCube& cube,
                                                  const SearchSpec& spec) {
  const std::size_t size = std::size_t(spec.population);
  const bool around = spec.method == SearchMethod::cmaes || spec.method == SearchMethod::xnes;
  const std::vector<double> u0 = cube.to_unit(x0);
  std::vector<std::vector<double>> points = {u0};
  for (auto u : latin_hypercube(size - 1, x0.size(), spec.seed)) {
    if (around)
      for (std::size_t k = 0; k < u.size(); ++k) u[k] = std::clamp(u0[k] + spec.sigma0 * (2.0 * u[k] - 1.0), 0.0, 1.0);
    points.push_back(std::move(u));
  }
  return points;
}

// pagmo's algorithms stop on their own when their population's costs lie within ftol (the noise threshold): an
// evolve() that evaluated nothing. The budget is checked before each generation.
template <class Method>
SearchResult evolve_population(SearchObjective& objective, Method method, const UnitCube& cube,
                               const std::vector<double>& x0, const SearchSpec& spec) {
  const std::size_t n = cube.lower.size();
  pagmo::population pop(pagmo::problem(CostProblem{&objective, &cube, nullptr, n}), 0u, 0u);
  // Announced as the method will ask for them: mapped from the cube (the round trip may move a point by an ulp).
  const std::vector<std::vector<double>> first_u = first_generation(x0, cube, spec);
  std::vector<std::vector<double>> first;
  for (const auto& u : first_u) first.push_back(cube.to_box(u));
  objective.ahead(first);
  for (const auto& u : first_u) pop.push_back(u);
  SearchResult r;
  r.stop_reason = "maximum number of evaluations reached";
  while (objective.evaluations() + spec.population <= spec.max_evaluations) {
    objective.ahead(next_generation(method, pop, cube));
    const int before = objective.evaluations();
    pop = method.evolve(pop);
    if (objective.evaluations() == before) {
      r.stop_reason = "population converged (its costs within the noise threshold)";
      break;
    }
    ++r.generations;
  }
  r.x = cube.to_box(pop.champion_x());
  r.cost = pop.champion_f()[0];
  return r;
}

// A method that evaluates one point at a time, pagmo's or NLopt's: the objective answers each request.
SearchResult compass(SearchObjective& objective, const UnitCube& cube, const std::vector<double>& x0,
                     const SearchSpec& spec) {
  const std::size_t n = cube.lower.size();
  pagmo::population pop(pagmo::problem(CostProblem{&objective, &cube, nullptr, n, spec.max_evaluations}), 0u, 0u);
  pop.push_back(cube.to_unit(x0));
  const int left = spec.max_evaluations - objective.evaluations();
  if (left > 0) {
    pagmo::compass_search method(unsigned(left), 0.2, std::max(spec.xtol, 1e-6), 0.5);
    pop = method.evolve(pop);
  }
  SearchResult r;
  r.x = cube.to_box(pop.champion_x());
  r.cost = pop.champion_f()[0];
  r.stop_reason = objective.evaluations() >= spec.max_evaluations ? "maximum number of evaluations reached"
                                                                    : "step below xtol";
  return r;
}

// NLopt leaves its x undefined when it is stopped: the best point is kept here.
struct NloptBest {
  std::vector<double> u;
  double cost = std::numeric_limits<double>::infinity();
};

SearchResult nlopt_search(SearchObjective& objective, const UnitCube& cube, const std::vector<double>& x0,
                          const SearchSpec& spec) {
  const unsigned n = unsigned(cube.lower.size());
  const nlopt::algorithm algorithm = spec.method == SearchMethod::sbplx    ? nlopt::LN_SBPLX
                                     : spec.method == SearchMethod::bobyqa ? nlopt::LN_BOBYQA
                                     : spec.method == SearchMethod::crs2   ? nlopt::GN_CRS2_LM
                                                                           : nlopt::G_MLSL_LDS;
  nlopt::srand(spec.seed);  // CRS2 and MLSL draw points: the same ones on every run and rank
  nlopt::opt opt(algorithm, n);
  opt.set_lower_bounds(std::vector<double>(n, 0.0));
  opt.set_upper_bounds(std::vector<double>(n, 1.0));
  const auto stops = [&](nlopt::opt& o) {
    o.set_xtol_rel(spec.xtol);
    o.set_ftol_rel(spec.ftol_rel);
    if (spec.ftol_abs > 0.0) o.set_ftol_abs(spec.ftol_abs);
  };
  stops(opt);
  if (spec.method == SearchMethod::mlsl) {
    nlopt::opt local(nlopt::LN_SBPLX, n);
    stops(local);
    local.set_initial_step(std::vector<double>(n, spec.initial_step));
    opt.set_local_optimizer(local);
  } else if (spec.method != SearchMethod::crs2) {
    opt.set_initial_step(std::vector<double>(n, spec.initial_step));
  }
  const int left = spec.max_evaluations - objective.evaluations();
  opt.set_maxeval(std::max(left, 1));
  NloptBest best_seen;
  // NLopt's global methods may ask for a point or two beyond their maxeval: the budget is the objective's.
  NloptCall call(opt, [&](const std::vector<double>& u) {
    if (objective.evaluations() >= spec.max_evaluations) throw nlopt::forced_stop();
    const double f = objective.cost(cube.to_box(u));
    if (f < best_seen.cost) best_seen.cost = f, best_seen.u = u;
    return f;
  });
  std::vector<double> u = cube.to_unit(x0);
  double best = 0.0;
  SearchResult r;
  try {
    r.stop_reason = nlopt_stop_reason(int(call.optimize(opt, u, best)));
  } catch (const nlopt::roundoff_limited&) {
    r.stop_reason = "round-off limited";
  } catch (const nlopt::forced_stop&) {  // the budget's stop (the objective's own errors are rethrown)
    r.stop_reason = "maximum number of evaluations reached";
  }
  r.x = cube.to_box(best_seen.u.empty() ? u : best_seen.u);
  r.cost = best_seen.u.empty() ? best : best_seen.cost;
  return r;
}
}  // namespace

std::string_view method_name(SearchMethod m) {
  for (const auto& e : kMethods)
    if (e.method == m) return e.name;
  return "?";
}

std::string_view nlopt_stop_reason(int result) {
  switch (nlopt::result(result)) {
    case nlopt::SUCCESS: return "success";
    case nlopt::STOPVAL_REACHED: return "stopval reached";
    case nlopt::FTOL_REACHED: return "ftol reached";
    case nlopt::XTOL_REACHED: return "xtol reached";
    case nlopt::MAXEVAL_REACHED: return "maximum number of evaluations reached";
    case nlopt::MAXTIME_REACHED: return "maximum time reached";
    default: return "stopped";
  }
}

std::string_view method_title(SearchMethod m) {
  for (const auto& e : kMethods)
    if (e.method == m) return e.title;
  return "?";
}

std::optional<SearchMethod> method_from_name(std::string_view name) {
  for (const auto& e : kMethods)
    if (e.name == name) return e.method;
  return std::nullopt;
}

std::string method_names() {
  std::string out;
  for (const auto& e : kMethods) out += fmt::format("{}{}", out.empty() ? "" : ", ", e.name);
  return out;
}

bool population_method(SearchMethod m) {
  return m == SearchMethod::cmaes || m == SearchMethod::xnes || m == SearchMethod::sade || m == SearchMethod::pso;
}

SearchResult search(SearchObjective& objective, const std::vector<double>& x0, const SearchSpec& spec) {
  const UnitCube cube{spec.lower, spec.upper};
  const unsigned seed = unsigned(spec.seed);
  if (population_method(spec.method) && spec.population < 5)
    throw std::invalid_argument(fmt::format("{} needs a population of at least 5, got {}", method_name(spec.method),
                                            spec.population));
  // One generation per evolve(), the method's state kept between them (memory = true). No step tolerance: the
  // steps of a population shrink and grow again with the landscape (an ill-conditioned valley first shrinks them
  // across it), so a small step is not a converged search; the noise threshold and the budget stop it.
  switch (spec.method) {
    case SearchMethod::cmaes:
      return evolve_population(
          objective, pagmo::cmaes(1u, -1, -1, -1, -1, spec.sigma0, spec.ftol_abs, 0.0, true, true, seed), cube, x0,
          spec);
    case SearchMethod::xnes:
      return evolve_population(
          objective, pagmo::xnes(1u, -1, -1, -1, spec.sigma0, spec.ftol_abs, 0.0, true, true, seed), cube, x0, spec);
    case SearchMethod::sade:
      return evolve_population(objective, pagmo::sade(1u, 2u, 1u, spec.ftol_abs, 0.0, true, seed), cube, x0, spec);
    case SearchMethod::pso:
      // The generational variant: every particle moves from the previous generation's state (one batch).
      return evolve_population(objective, pagmo::pso_gen(1u, 0.7298, 2.05, 2.05, 0.5, 5u, 2u, 4u, true, seed), cube,
                               x0, spec);
    case SearchMethod::compass_search: return compass(objective, cube, x0, spec);
    case SearchMethod::sbplx:
    case SearchMethod::bobyqa:
    case SearchMethod::crs2:
    case SearchMethod::mlsl: return nlopt_search(objective, cube, x0, spec);
    case SearchMethod::nelder_mead: break;
  }
  throw std::invalid_argument("search: Nelder-Mead runs in calibration.cpp, with its restarts");
}

}  // namespace aerobpm
