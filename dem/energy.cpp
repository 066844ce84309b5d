// The total energy of a system (dem/step.hpp): a diagnostic of the tests and the output.
#include "dem/models.hpp"
#include "dem/step.hpp"
#include "dem/wall_contacts.hpp"

namespace cf::dem {

Energy energy(const System& s) {
  return ContactLaws::visit(s.model.law, [&](auto law) {
    using Law = decltype(law);
    const Particles& p = s.p;
    Energy e{0, 0, 0};
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (!p.active[i]) continue;
      e.kinetic += 0.5 * p.mass[i] * dot(p.velocity[i], p.velocity[i]);
      if (p.inv_inertia[i] > 0) e.kinetic += 0.5 / p.inv_inertia[i] * dot(p.omega[i], p.omega[i]);
      e.potential -= p.mass[i] * dot(s.model.gravity, p.position[i]);
      for (int q = s.nl.start[i]; q < s.nl.start[i + 1]; ++q) {
        const int j = s.nl.index[static_cast<std::size_t>(q)];
        if (!p.active[j]) continue;
        const double reach = p.radius[i] + p.radius[j];
        const double ov = reach - norm(p.position[i] - p.position[j]);
        if (ov > 0) e.elastic += Law::elastic_energy(ov, p.radius[i] * p.radius[j] / reach, s.model.particle);
      }
      for_each_wall(s.walls, enabled_walls(s.walls), p.position[i], p.radius[i], [&](const WallTouch& w) {
        e.elastic += Law::elastic_energy(p.radius[i] - w.distance, p.radius[i], s.model.wall);
      });
    }
    return e;
  });
}

}  // namespace cf::dem
