// The search methods of step 2 (calibrate/optimizer.hpp) on costs of known minimum: each method reaches it from a
// start away from it, within the box and the budget, the same way on every run; the population methods announce
// every generation (ahead) before they ask for its costs, so that a generation is one batch.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include "calibrate/optimizer.hpp"

using namespace aerobpm;

namespace {
// A curved valley in the law's box (eps_y, beta, alpha), minimum 0 at the truth: the cost of a bond law whose
// parameters trade off (log alpha against log |beta|), as the calibration's does.
const std::vector<double> kLower = {0.005, -3.0, 1.0}, kUpper = {0.2, -0.01, 300.0};
const std::vector<double> kTruth = {0.045, -0.5, 20.0};

double valley(const std::vector<double>& x) {
  const double a = std::log(x[0] / kTruth[0]), b = std::log(x[1] / kTruth[1]), c = std::log(x[2] / kTruth[2]);
  return 100.0 * a * a + 10.0 * (b - 0.5 * c) * (b - 0.5 * c) + 0.1 * c * c;
}

struct Recorder final : SearchObjective {
  std::set<std::vector<double>> announced;
  int calls = 0, unannounced = 0;
  bool inside = true;
  double cost(const std::vector<double>& x) override {
    ++calls;
    if (!announced.count(x)) ++unannounced;
    for (std::size_t k = 0; k < x.size(); ++k) inside = inside && x[k] >= kLower[k] && x[k] <= kUpper[k];
    return valley(x);
  }
  void ahead(const std::vector<std::vector<double>>& xs) override { announced.insert(xs.begin(), xs.end()); }
  int evaluations() const override { return calls; }
};

SearchSpec spec_for(SearchMethod m, int budget) {
  SearchSpec s;
  s.method = m;
  s.lower = kLower, s.upper = kUpper;
  s.max_evaluations = budget;
  s.xtol = 1e-6, s.ftol_rel = 1e-8;
  s.seed = 7;
  return s;
}
}  // namespace

TEST_CASE("search: every method of pagmo2 and NLopt finds a curved valley's minimum inside the box", "[search]") {
  const std::vector<double> start = {0.0352, -0.3, 30.0};  // the paper's values
  struct Case {
    SearchMethod method;
    int budget;
    double cost;  // at most this at the end (the start costs 6.0)
  };
  // Global methods spend their budget on the whole box, and xNES adapts its shape slowly in this valley (0.74
  // after 1,200 evaluations): they are asked for less.
  for (const Case& c : {Case{SearchMethod::cmaes, 1200, 1e-6}, Case{SearchMethod::xnes, 1200, 1.0},
                        Case{SearchMethod::sbplx, 1200, 1e-6}, Case{SearchMethod::bobyqa, 1200, 1e-6},
                        Case{SearchMethod::compass_search, 1200, 1e-3}, Case{SearchMethod::sade, 1200, 1e-2},
                        Case{SearchMethod::pso, 1200, 5e-2}, Case{SearchMethod::crs2, 1200, 1e-2},
                        Case{SearchMethod::mlsl, 1200, 1e-2}}) {
    INFO(method_name(c.method));
    Recorder r;
    const SearchResult res = search(r, start, spec_for(c.method, c.budget));
    CHECK(valley(start) > 5.0);
    CHECK(res.cost <= c.cost);
    CHECK(res.cost == valley(res.x));
    CHECK(r.inside);
    CHECK(r.calls <= c.budget);
    if (population_method(c.method)) CHECK(r.unannounced == 0);
  }
}

TEST_CASE("search: a method's path is the same on every run (pagmo's and NLopt's generators seeded)", "[search]") {
  for (SearchMethod m : {SearchMethod::cmaes, SearchMethod::sade, SearchMethod::crs2}) {
    INFO(method_name(m));
    Recorder a, b;
    const SearchResult ra = search(a, {0.0352, -0.3, 30.0}, spec_for(m, 300));
    const SearchResult rb = search(b, {0.0352, -0.3, 30.0}, spec_for(m, 300));
    CHECK(ra.x == rb.x);
    CHECK(ra.cost == rb.cost);
    CHECK(a.calls == b.calls);
  }
}

TEST_CASE("search: method names round-trip, an unknown one is refused", "[search]") {
  for (SearchMethod m : {SearchMethod::nelder_mead, SearchMethod::cmaes, SearchMethod::mlsl})
    CHECK(method_from_name(method_name(m)) == m);
  CHECK_FALSE(method_from_name("simplex"));
  CHECK(method_names().find("cmaes") != std::string::npos);
}

TEST_CASE("search: NLopt's methods stop at the objective's budget and pass its errors on with their message",
          "[search]") {
  for (SearchMethod m : {SearchMethod::sbplx, SearchMethod::bobyqa, SearchMethod::crs2, SearchMethod::mlsl}) {
    INFO(method_name(m));
    Recorder budget;
    const SearchResult r = search(budget, {0.0352, -0.3, 30.0}, spec_for(m, 40));
    CHECK(budget.calls == 40);
    CHECK(r.stop_reason == "maximum number of evaluations reached");
    CHECK(r.cost == valley(r.x));

    struct Failing final : SearchObjective {
      int calls = 0;
      double cost(const std::vector<double>& x) override {
        if (++calls == 5) throw std::runtime_error("disk full while writing log.csv");
        return valley(x);
      }
      void ahead(const std::vector<std::vector<double>>&) override {}
      int evaluations() const override { return calls; }
    } failing;
    CHECK_THROWS_WITH(search(failing, {0.0352, -0.3, 30.0}, spec_for(m, 40)), "disk full while writing log.csv");
    CHECK(failing.calls == 5);  // CRS2, which draws its first population to the end, runs nothing more
  }
}
