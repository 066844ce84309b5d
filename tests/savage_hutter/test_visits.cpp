// The schemes' shortcuts change nothing: skipping the dry columns (rows.hpp; NOC's steps and
// central-upwind's right-hand sides) and splitting NOC's rows among threads (core/team.hpp) give
// the state of visiting every cell on one thread, to the bit (docs/physics.md §3, "Dry regions").
#include <gtest/gtest.h>

#include <atomic>
#include <cstring>

#include "core/team.hpp"
#include "helpers.hpp"
#include "savage_hutter/solver.hpp"

using namespace cf;
using namespace cf::sh;

namespace {

test::TestCase default_at(const std::string& cells_s, const std::string& cells_y, const std::string& scheme = "noc") {
  return test::make_case(std::string(default_case_text()),
                         {"sh.cells_s=" + cells_s, "sh.cells_y=" + cells_y, "sh.scheme=" + scheme});
}

bool same_bits(const Fields& a, const Fields& b) {
  return a.data.size() == b.data.size() &&
         std::memcmp(a.data.data(), b.data.data(), a.data.size() * sizeof(double)) == 0;
}

}  // namespace

TEST(Team, EveryThreadRunsEveryJobOnce) {
  Team team(2);
  ASSERT_EQ(team.size(), 2);
  std::atomic<int> calls[2] = {0, 0};
  for (int job = 0; job < 1000; ++job) team.run([&](int i) { calls[i].fetch_add(1); });
  EXPECT_EQ(calls[0].load(), 1000);
  EXPECT_EQ(calls[1].load(), 1000);
  long rows[10] = {};
  team.for_rows(3, 13, true, [&](long iy, int) { ++rows[iy - 3]; });
  for (long r : rows) EXPECT_EQ(r, 1);
}

class Visits : public ::testing::TestWithParam<std::string> {};

// Through the impact on the dam and the first deposits (0.6 s on 20 mm cells: held cells, the
// rest exchanges, the dam phase): the visited columns, or every column always (NOC's steps,
// central-upwind's right-hand sides, three per step).
TEST_P(Visits, SkippingDryColumnsGivesTheFullVisitToTheBit) {
  auto t = default_at("96", "55", GetParam());
  Solver fast = make_solver(t.c, t.s), full = make_solver(t.c, t.s);
  full.scratch.rows.every_column = full.scratch.stage_rows.every_column = true;
  int compared = 0;
  while (fast.t < 0.6) {
    step(fast, 0.6);
    step(full, 0.6);
    ASSERT_EQ(fast.t, full.t);
    if (fast.steps % 20 == 0) {
      ASSERT_TRUE(same_bits(fast.w, full.w)) << "t = " << fast.t;
      ++compared;
    }
  }
  EXPECT_TRUE(same_bits(fast.w, full.w));
  EXPECT_GT(compared, 3);
}

INSTANTIATE_TEST_SUITE_P(BothSchemes, Visits, ::testing::Values("noc", "central_upwind"));

// 10 mm cells (above parallel_cells, so the rows are split) to 0.3 s: two threads, one.
TEST(Threads, TwoThreadsGiveOneThreadsStateToTheBit) {
  auto t = default_at("192", "110");
  Solver one = make_solver(t.c, t.s), two = make_solver(t.c, t.s);
  one.team = std::make_unique<Team>(1);
  two.team = std::make_unique<Team>(2);
  ASSERT_GT(one.model.cells(), parallel_cells);
  advance_to(one, 0.3);
  advance_to(two, 0.3);
  EXPECT_EQ(one.steps, two.steps);
  EXPECT_TRUE(same_bits(one.w, two.w));
}
