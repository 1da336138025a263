#pragma once
// The global phase of a calibration: a space-filling design over the box of the bounds, evaluated before the
// simplex, so that the simplex starts from the best points found anywhere in the box and not only from the
// user's start (calibration.hpp).
#include <cstdint>
#include <vector>

#include "calibrate/search_api.hpp"

namespace aerobpm {

// A Latin hypercube of `points` points in [0, 1]^dims: each coordinate takes every one of `points` equal strata
// once, at a random position inside it. Of `candidates` such designs the one with the largest smallest distance
// between two points is kept (maximin). Deterministic for a seed, on every platform (its own generator, no
// std:: distributions).
AEROBPM_SEARCH_API std::vector<std::vector<double>> latin_hypercube(std::size_t points, std::size_t dims,
                                                                    std::uint64_t seed, int candidates = 20);

// A point u of the unit cube mapped into the box [lower, upper]: on a log scale along a coordinate whose bounds
// have one sign and span more than a decade (the bond law's parameters span orders of magnitude), else linearly.
AEROBPM_SEARCH_API std::vector<double> map_to_box(const std::vector<double>& u, const std::vector<double>& lower,
                                                  const std::vector<double>& upper);
// Its inverse: the point of the unit cube that map_to_box takes to x (x inside the box).
AEROBPM_SEARCH_API std::vector<double> map_from_box(const std::vector<double>& x, const std::vector<double>& lower,
                                                    const std::vector<double>& upper);

}  // namespace aerobpm
