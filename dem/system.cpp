#include "dem/system.hpp"

#include <numbers>

namespace cf::dem {

void Particles::resize(std::size_t n) {
  for (auto* v : {&position, &velocity, &omega, &force, &torque, &base_force, &dam_force}) v->resize(n);
  star.resize(n);
  for (auto* v : {&radius, &mass, &inv_mass, &inv_inertia, &rolling_load}) v->resize(n);
  id.resize(n);
  active.resize(n, 1);
  contacts.resize(n);
  wall_used.resize(n);
  wall_partner.resize(n * max_wall_contacts, no_partner);
  wall_spring.resize(n * max_wall_contacts);
  wall_rolling.resize(n * max_wall_contacts);
  asleep.resize(n, state_awake);
  calm.resize(n);
  loaded.resize(n);
  stir.resize(n);
  wake.resize(n);
}

std::size_t Particles::add(V3 x, double r, double density) {
  const std::size_t i = size();
  resize(i + 1);
  position[i] = x;
  radius[i] = r;
  mass[i] = density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  inv_mass[i] = 1.0 / mass[i];
  inv_inertia[i] = 1.0 / (0.4 * mass[i] * r * r);  // solid sphere
  id[i] = static_cast<int>(i);
  active[i] = 1;
  return i;
}

std::vector<std::size_t> id_order(const Particles& p) {
  std::vector<std::size_t> order(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) order[static_cast<std::size_t>(p.id[i])] = i;
  return order;
}

}  // namespace cf::dem
