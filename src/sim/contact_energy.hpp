// The elastic energy the grain-grain contacts hold: with the grains' kinetic and potential
// energy, the part of an energy balance that is neither motion nor dissipation (the bounce
// probe's split of the work a lander did on the ground into what the grains carry away, what
// their contacts hold, and what they dissipated).
#pragma once

namespace regolith {

class Simulation;

// J: over the neighbour list's entries, 1/2 k_n x^2 of each Hooke spring in overlap x > 0,
// and for each contact begun (its history kept) 1/2 k_t |S|^2 of the tangential spring
// (linear_history) and 1/2 k_r |S_r|^2 of the sds rolling spring: the potentials of those
// linear springs (F = -k x, F_t = k_t S, F_r = k_r S_r; the dashpots and sliders hold none).
// NaN if a pair of the run uses a sub-model whose stored energy is not counted here (hertz,
// mindlin, sds twisting, cohesion). Grain-wall and grain-body contacts are not included.
double grain_contact_elastic_energy(const Simulation& sim);

}  // namespace regolith
