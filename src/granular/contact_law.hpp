// The data of the soft-sphere contact law: history, per-pair parameters, kinematics, result.
// The law itself is composed of sub-models, one file each in granular/contact_models/, listed
// in granular/contact_models/registry.hpp; the kernel that composes them is
// granular/contact_kernel.hpp.
//
// Conventions: n points from grain i towards its partner j (a grain or a wall); the force
// returned acts on i, and -force acts on j at the same contact point.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "../core/state_archive.hpp"
#include "../core/types.hpp"

namespace regolith {

// The sub-models of each stage, in the order of their registration (contact_models/registry.hpp
// checks that the orders agree).
enum class NormalModel { kHooke, kHertz };
enum class TangentialModel { kNone, kLinearHistory, kMindlin };
enum class RollingModel { kNone, kSds, kKinetic };
enum class TwistingModel { kNone, kSds, kKinetic };
enum class CohesionModel { kNone, kLinear };

// The sub-models of one material pair.
struct ContactModelChoice {
  NormalModel normal = NormalModel::kHooke;
  TangentialModel tangential = TangentialModel::kLinearHistory;
  RollingModel rolling = RollingModel::kNone;
  TwistingModel twisting = TwistingModel::kNone;
  CohesionModel cohesion = CohesionModel::kNone;
  bool operator==(const ContactModelChoice& o) const {
    return normal == o.normal && tangential == o.tangential && rolling == o.rolling &&
           twisting == o.twisting && cohesion == o.cohesion;
  }
};

// Spring history of one contact, carried over the whole contact and through neighbour rebuilds.
// A default-constructed history is that of a contact that has not begun.
struct ContactHistory {
  Vec3 tangential_spring = Vec3::Zero();  // m, tangential displacement S (Eq. 1.12)
  Vec3 rolling_spring = Vec3::Zero();     // m, rolling displacement (Luding 2008)
  double twisting_spring = 0.0;           // rad, accumulated relative twist angle
  // m/s, the closing speed (rate of change of the overlap) the kernel saw at the contact's last
  // step, from which the next step has the pair's closing acceleration. NaN until the contact
  // has had a step.
  double closing_speed = std::numeric_limits<double>::quiet_NaN();

  bool begun() const { return closing_speed == closing_speed; }  // false for NaN
};

// The history of a list's contacts in the group "history" of the current group: one field per
// quantity, (k,3) or (k), or (k/block, block, ...) for `block` slots per row (io/checkpoint.hpp).
void serialize_history(StateArchive& ar, std::vector<ContactHistory>& history,
                       std::size_t block = 0);

// Which history quantities the sub-models in use keep, and where each sits in a list entry of
// `stride` doubles; -1 for a quantity none of them keeps. Each sub-model declares whether it
// keeps its stage's quantity (`keeps_history`: tangential_spring 3 doubles, rolling_spring 3,
// twisting_spring 1; the normal models' onset resolution keeps closing_speed, 1). The default
// keeps all four (64 bytes an entry); Hooke + linear_history + sds rolling keeps 7 (56 bytes).
struct HistoryLayout {
  int tangential = 0, rolling = 3, twisting = 6, closing = 7;  // offsets, in doubles
  int stride = 8;                                              // doubles per entry

  static constexpr HistoryLayout of(bool tangential, bool rolling, bool twisting, bool closing) {
    HistoryLayout l{-1, -1, -1, -1, 0};
    if (tangential) l.tangential = std::exchange(l.stride, l.stride + 3);
    if (rolling) l.rolling = std::exchange(l.stride, l.stride + 3);
    if (twisting) l.twisting = std::exchange(l.stride, l.stride + 1);
    if (closing) l.closing = std::exchange(l.stride, l.stride + 1);
    return l;
  }
  // The quantities of both.
  constexpr HistoryLayout merged(const HistoryLayout& o) const {
    return of(tangential >= 0 || o.tangential >= 0, rolling >= 0 || o.rolling >= 0,
              twisting >= 0 || o.twisting >= 0, closing >= 0 || o.closing >= 0);
  }
  constexpr bool operator==(const HistoryLayout& o) const {
    return tangential == o.tangential && rolling == o.rolling && twisting == o.twisting &&
           closing == o.closing && stride == o.stride;
  }
  constexpr bool operator!=(const HistoryLayout& o) const { return !(*this == o); }
  // "tangential_spring, closing_speed": the quantities kept, for messages.
  std::string names() const;
};

// An entry of layout `l` at `e` into a working history (the quantities not kept as for a
// contact not begun), and back (only the kept quantities). With `l` a compile-time constant
// (a compiled combination's layout) each compiles to the moves of the kept fields alone.
inline void load_history(const HistoryLayout& l, const double* e, ContactHistory& h) {
  h = ContactHistory{};
  if (l.tangential >= 0)
    h.tangential_spring = Vec3(e[l.tangential], e[l.tangential + 1], e[l.tangential + 2]);
  if (l.rolling >= 0) h.rolling_spring = Vec3(e[l.rolling], e[l.rolling + 1], e[l.rolling + 2]);
  if (l.twisting >= 0) h.twisting_spring = e[l.twisting];
  if (l.closing >= 0) h.closing_speed = e[l.closing];
}
// Whether the entry at `e` is that of a contact begun (ContactHistory::begun of the loaded
// entry), read from its closing speed alone.
inline bool history_begun(const HistoryLayout& l, const double* e) {
  return l.closing >= 0 && e[l.closing] == e[l.closing];  // false for NaN
}
inline void store_history(const HistoryLayout& l, const ContactHistory& h, double* e) {
  for (int d = 0; d < 3 && l.tangential >= 0; ++d) e[l.tangential + d] = h.tangential_spring[d];
  for (int d = 0; d < 3 && l.rolling >= 0; ++d) e[l.rolling + d] = h.rolling_spring[d];
  if (l.twisting >= 0) e[l.twisting] = h.twisting_spring;
  if (l.closing >= 0) e[l.closing] = h.closing_speed;
}

// The contact history of a list, `layout().stride` doubles per entry (the neighbour list's
// PairList::history). New entries are those of a contact not begun.
class HistoryStore {
 public:
  HistoryStore() = default;  // every quantity kept
  explicit HistoryStore(HistoryLayout layout) : layout_(layout) {}

  const HistoryLayout& layout() const { return layout_; }
  std::size_t size() const { return data_.size() / std::size_t(layout_.stride); }
  std::size_t bytes() const { return data_.capacity() * sizeof(double); }
  void resize(std::size_t entries);
  double* at(std::size_t k) { return data_.data() + k * std::size_t(layout_.stride); }
  const double* at(std::size_t k) const { return data_.data() + k * std::size_t(layout_.stride); }
  // Entry `to` takes entry `k` of `from`, which has the same layout.
  void copy(std::size_t to, const HistoryStore& from, std::size_t k) {
    std::copy_n(from.at(k), layout_.stride, at(to));
  }
  ContactHistory load(std::size_t k) const {
    ContactHistory h;
    load_history(layout_, at(k), h);
    return h;
  }
  void store(std::size_t k, const ContactHistory& h) { store_history(layout_, h, at(k)); }
  // Every entry as a full record, and back (the number of entries from `all`).
  std::vector<ContactHistory> all() const;
  void assign(const std::vector<ContactHistory>& all);
  // The same entries under another layout: a quantity the new layout adds starts as for a
  // contact not begun.
  void relayout(const HistoryLayout& layout);

  // The kept quantities in the group "history", as serialize_history; reading takes the layout
  // from the quantities the file holds.
  void serialize(StateArchive& ar);

 private:
  HistoryLayout layout_;
  std::vector<double> data_;  // (entries, stride)
};

// Parameters of one material pair, resolved before the hot loop. Damping coefficients are
// stored as C / sqrt(reduced mass) because the reduced mass differs from contact to contact:
//   C = -2 ln(eps) sqrt(k mu / (pi^2 + ln^2 eps))       (Schwartz et al. 2012, Eq. 6 and 7)
struct PairParams {
  double k_n = 0;      // N/m, normal spring
  double k_t = 0;      // N/m, tangential spring
  double damp_n = 0;   // C_n / sqrt(mu), sqrt(N/m)
  double damp_t = 0;   // C_t / sqrt(mu)
  double mu_s = 0;     // static (Coulomb) friction
  double mu_r = 0;     // rolling friction
  double mu_t = 0;     // twisting friction
  double k_r = 0;      // N/m, rolling spring (sds)
  double damp_r = 0;   // C_r / sqrt(mu) (sds)
  double k_tw = 0;     // N/m, twisting spring per unit R_eff^2 (sds): torque = k_tw R^2 theta
  double damp_tw = 0;  // C_tw / sqrt(mu) per unit R_eff^2 (sds)
  // Hertz-Mindlin (contact_models/hertz.hpp, mindlin.hpp)
  double e_star = 0;  // Pa, effective Young's modulus: 1/E* = (1-nu_a^2)/E_a + (1-nu_b^2)/E_b
  double g_star = 0;  // Pa, effective shear modulus: 1/G* = 2(2-nu_a)(1+nu_a)/E_a + ...
  double beta_n = 0;  // 1, -ln(eps_n) / sqrt(ln^2 eps_n + pi^2)
  double beta_t = 0;  // 1, the same for eps_t
  // cohesion (contact_models/cohesion.hpp)
  double cohesion = 0;        // Pa, tensile strength of a bond over the area pi R_eff^2
  double cohesion_range = 0;  // 1, how far beyond touching a bond holds, in units of R_eff
  ContactModelChoice models;  // the sub-models of this pair
};

// Damping coefficient per sqrt(reduced mass) for a spring k and restitution eps in (0,1].
// Schwartz et al. 2012 (Granular Matter 14:363), Eq. 6-7; eps = 1 gives no damping.
inline double damping_per_sqrt_mass(double k, double eps) {
  const double l = std::log(eps);
  return -2.0 * l * std::sqrt(k / (kPi * kPi + l * l));
}

// Duration of a linear spring-dashpot contact: pi sqrt(mu/k) sqrt(1 + ln^2 eps / pi^2).
inline double contact_duration(double k, double reduced_mass, double eps) {
  const double l = std::log(eps);
  return kPi * std::sqrt(reduced_mass / k) * std::sqrt(1.0 + l * l / (kPi * kPi));
}

// Geometry and kinematics of one contact, computed by the shape-pair routine.
struct ContactKinematics {
  Vec3 normal;              // unit, from i towards j
  double overlap;           // m; may be <= 0 for a pair that closes the gap within the step
  double lever_i;           // m, centre of i to the contact point
  Vec3 relative_velocity;   // m/s, j's surface minus i's surface at the contact point
  Vec3 relative_spin;       // rad/s, omega_i - omega_j
  double reduced_mass;      // kg
  double inv_reduced_mass;  // 1/kg, 1/m_i + 1/m_j (kept so the kernel multiplies, not divides)
  double reduced_inertia;   // kg m^2, for the kinetic rolling/twisting limiter
  double effective_radius;  // m, l_i l_j / (l_i + l_j); l_i against a wall
  double hertz_radius;      // m, r_i r_j / (r_i + r_j); r_i against a wall (taken as flat)
};

struct ContactResult {
  Vec3 force;           // N, on i at the contact point (-force on j)
  Vec3 couple;          // N m, pure couple on i from rolling and twisting (-couple on j)
  double normal_force;  // N, signed magnitude of the normal force (positive = repulsive)
  bool touching;        // false: no overlap anywhere in the step; no force, history to reset
};

// The part of the kick interval [t - dt/2, t + dt/2] in which the overlap x(s) = x + u s is
// positive (u the closing speed): `fraction` of the interval, and the overlap at its midpoint.
// fraction = 1, x_mid = x for a contact that lasts the whole interval.
inline void overlap_in_interval(double x, double u, double half_dt, double& fraction,
                                double& x_mid) {
  const double reach = std::abs(u) * half_dt;
  if (x >= reach) {  // the common case: in contact over the whole interval
    fraction = 1.0;
    x_mid = x;
    return;
  }
  if (x <= -reach) {
    fraction = 0.0;
    x_mid = 0.0;
    return;
  }
  // the contact begins (u > 0) or ends (u < 0) at s = -x/u inside the interval
  const double s_edge = -x / u;
  const double s0 = u > 0 ? s_edge : -half_dt, s1 = u > 0 ? half_dt : s_edge;
  fraction = (s1 - s0) / (2.0 * half_dt);
  x_mid = x + u * 0.5 * (s0 + s1);
}

}  // namespace regolith
