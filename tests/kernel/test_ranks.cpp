// Work spread over ranks (kernel/ranks.hpp) in one process, and results as bytes between them (kernel/wire.hpp):
// the bytes give back every bit (NaN payloads and negative zeros included), a message cut short is refused, and
// map() returns the items in their order and throws an item's own exception. The same over several MPI ranks:
// tests/parallel/ranks_test.sh.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "kernel/ranks.hpp"

using namespace aerobpm;

namespace {
struct Inner {
  std::vector<Vec3> points;
  std::string label;
};
auto wire_fields(Inner& i) { return std::tie(i.points, i.label); }

struct Outer {
  double x = 0.0;
  std::uint8_t flag = 0;
  std::vector<double> values;
  std::vector<Inner> inner;
};
auto wire_fields(Outer& o) { return std::tie(o.x, o.flag, o.values, o.inner); }

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
}  // namespace

TEST_CASE("wire: a struct of numbers, strings, vectors and Vec3 comes back bit for bit", "[ranks]") {
  Outer o;
  o.x = -0.0;
  o.flag = 7;
  o.values = {std::numeric_limits<double>::quiet_NaN(), 1e-310, -1.0 / 3.0};
  o.inner = {{{Vec3(1, 2, 3), Vec3(0.1, -0.2, 1e300)}, "specimen 1"}, {{}, ""}};
  const Outer back = from_bytes<Outer>(to_bytes(o));
  CHECK(same_bits(back.x, o.x));
  CHECK(back.flag == 7);
  REQUIRE(back.values.size() == 3);
  for (std::size_t k = 0; k < 3; ++k) CHECK(same_bits(back.values[k], o.values[k]));
  REQUIRE(back.inner.size() == 2);
  CHECK(back.inner[0].points == o.inner[0].points);
  CHECK(back.inner[0].label == "specimen 1");
  CHECK(back.inner[1].points.empty());

  const std::string bytes = to_bytes(o);
  CHECK_THROWS_WITH(from_bytes<Outer>(bytes.substr(0, bytes.size() - 1)), Catch::Contains("cut short"));
  CHECK_THROWS_WITH(from_bytes<Outer>(bytes + "x"), Catch::Contains("longer"));
}

TEST_CASE("ranks: one process runs every item, in item order, side by side or not", "[ranks]") {
  const Ranks& one = Ranks::single();
  CHECK(one.size() == 1);
  CHECK(one.root());
  CHECK(one.own_items(3) == std::vector<std::size_t>{0, 1, 2});
  for (bool side_by_side : {false, true}) {
    const auto squares = one.map<double>(
        5, [](std::size_t i) { return double(i * i); }, [](std::size_t i) { return std::to_string(i); },
        side_by_side);
    CHECK(squares == std::vector<double>{0, 1, 4, 9, 16});
  }
  CHECK(one.map<double>(0, [](std::size_t) { return 1.0; }, [](std::size_t) { return ""; }).empty());
  CHECK(one.from_root([] { return std::string("root's"); }) == "root's");
}

TEST_CASE("ranks: in one process an item's exception is thrown as it was", "[ranks]") {
  const auto run = [](std::size_t i) -> double {
    if (i == 2) throw std::invalid_argument("no specimen 3");
    return 1.0;
  };
  for (bool side_by_side : {false, true})
    CHECK_THROWS_AS(Ranks::single().map<double>(4, run, [](std::size_t) { return ""; }, side_by_side),
                    std::invalid_argument);
  CHECK_THROWS_WITH(Ranks::single().on_root([] { throw std::runtime_error("disk full"); }), "disk full");
  CHECK(std::string(ItemFailure(2, "specimen 3 of 3 (seed 5)", "no file").what()) ==
        "rank 2 failed on item 'specimen 3 of 3 (seed 5)': no file");
}
