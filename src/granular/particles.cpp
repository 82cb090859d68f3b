#include "granular/particles.hpp"

namespace regolith {

bool Particles::consistent() const {
  const std::size_t n = size();
  return position.size() == n && velocity.size() == n && spin.size() == n && force.size() == n &&
         torque.size() == n && image.size() == n && mass.size() == n && inv_mass.size() == n &&
         inv_inertia.size() == n && material.size() == n && id.size() == n;
}

void Particles::serialize(StateArchive& ar) {
  if (!ar.reading() && !consistent()) ar.fail("the grain arrays differ in length");
  ar.field("position", position, "m");
  ar.field("velocity", velocity, "m/s");
  ar.field("spin", spin, "rad/s");
  ar.field("force", force, "N");  // of the last force pass, which the next kick applies
  ar.field("torque", torque, "N m");
  // (a checkpoint or saved bed of before periodic boxes has none: no period crossed)
  if (!ar.reading() || ar.has("image"))
    ar.field("image", image, "1");
  else
    image.assign(position.size(), Image::Zero());
  ar.field("radius", radius, "m");
  ar.field("mass", mass, "kg");
  ar.field("inv_mass", inv_mass, "1/kg");
  ar.field("inv_inertia", inv_inertia, "1/(kg m^2)");
  ar.field("material", material, "1");  // index into the scenario's materials
  ar.field("id", id, "1");
  if (ar.reading() && !consistent()) ar.fail("the grain arrays differ in length");
}

}  // namespace regolith
