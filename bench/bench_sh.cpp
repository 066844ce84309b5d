// Savage-Hutter benchmark: cell updates per second on the default case (383 x 220 cells).
// Usage: bench_sh [end_time_s [scheme]]; prints one line per scheme. A cell update is one cell
// of the grid advanced by one step (a NOC half step, or one SSP-RK3 step of three stages);
// dry cells count, as the grid covers the whole chute.
#include <fmt/format.h>
#include <omp.h>

#include <chrono>
#include <string>

#include "app/full_case.hpp"
#include "savage_hutter/phases.hpp"
#include "savage_hutter/solver.hpp"

int main(int argc, char** argv) {
  const double end = argc > 1 ? std::stod(argv[1]) : 1.0;
  const std::vector<std::string> schemes =
      argc > 2 ? std::vector<std::string>{argv[2]} : std::vector<std::string>{"noc", "central_upwind"};
  for (const auto& scheme : schemes) {
    const auto fc = cf::app::load_case("", {"sh.scheme=" + scheme});
    cf::sh::Solver S = cf::sh::make_solver(fc.base, fc.sh);
    const double cells = static_cast<double>(S.model.grid.ns() * S.model.grid.ny());
    const auto t0 = std::chrono::steady_clock::now();
    const std::clock_t c0 = std::clock();
    cf::sh::advance_to(S, end);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    long wet = 0;
    for (std::size_t k = 0; k < S.model.cells(); ++k) wet += S.w.h()[k] > 0.0;
    fmt::print(
        "sh {:>14}: {} x {} cells, {} threads, t = {} s in {} steps, wall {:.2f} s, cpu {:.2f} s: "
        "{:.3g} cell updates/s (wall), {:.3g} per cpu-second; wet cells at the end {}\n",
        scheme, S.model.grid.ns(), S.model.grid.ny(), omp_get_max_threads(), end, S.steps, wall, cpu,
        static_cast<double>(S.steps) * cells / wall, static_cast<double>(S.steps) * cells / cpu, wet);
  }
}
