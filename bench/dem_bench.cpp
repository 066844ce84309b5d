// DEM benchmark: particle-steps per second of the default case's material in its cap, closed
// (a dense settling pack) and then released down the 40 degree chute with the dam, and the
// peak memory. Prints figures; asserts nothing.
//   bench_dem [particles = 18462] [steps = 2000] [threads = 0: all]
#include <fmt/format.h>
#include <omp.h>
#include <sys/resource.h>

#include <chrono>
#include <cstdlib>

#include "app/full_case.hpp"
#include "dem/neighbours.hpp"
#include "dem/release.hpp"
#include "dem/step.hpp"

using namespace cf;
using namespace cf::dem;

namespace {

double measure(System& s, long steps) {
  const auto t0 = std::chrono::steady_clock::now();
  for (long k = 0; k < steps; ++k) step(s);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  const long n = argc > 1 ? std::atol(argv[1]) : 18462;
  const long steps = argc > 2 ? std::atol(argv[2]) : 2000;
  const int threads = argc > 3 ? std::atoi(argv[3]) : 0;
  if (threads > 0) omp_set_num_threads(threads);
  const app::FullCase fc = app::load_case("", {fmt::format("release.particles={}", n)});
  const Chute chute = fc.base.chute_geometry();
  System s;
  s.model = make_model(fc.base, fc.dem);
  s.nl.skin = fc.dem.neighbour_skin;
  insert_in_cap(fc.base, chute, n, s.p);  // full size: the lattice overlaps push the pack apart
  s.walls.chute = &chute;
  s.walls.cap = true;
  s.walls.side_walls = true;
  s.walls.remove_at_end = false;
  build_neighbours(s);  // the pairs and which walls each particle is near (dem/neighbours.hpp)
  compute_forces(s);
  measure(s, steps / 4);  // the first violent steps
  const long builds0 = s.nl.builds;
  const double t_closed = measure(s, steps);
  fmt::print("closed cap:  {} particles, {} steps, {:.2f} s: {:.3g} particle-steps/s, {} neighbour builds\n", n, steps,
             t_closed, static_cast<double>(n * steps) / t_closed, s.nl.builds - builds0);
  s.walls = make_walls(chute, fc.base);
  measure(s, steps);  // falling free of the cap
  const long builds1 = s.nl.builds;
  const double t_flow = measure(s, steps);
  fmt::print("released:    {} particles, {} steps, {:.2f} s: {:.3g} particle-steps/s, {} neighbour builds\n", n, steps,
             t_flow, static_cast<double>(n * steps) / t_flow, s.nl.builds - builds1);
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  fmt::print("threads {}, peak memory {:.1f} MB ({:.0f} bytes per particle)\n", omp_get_max_threads(),
             static_cast<double>(u.ru_maxrss) / 1024.0,
             static_cast<double>(u.ru_maxrss) * 1024.0 / static_cast<double>(n));
  return 0;
}
