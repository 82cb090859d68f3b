// The registry of recorders (recorders.hpp): one entry per output quantity, and what follows
// from the list — the run file's grain fields, the time-series columns of a run, the docs table.
#include "sim/recorders.hpp"

#include <algorithm>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include "sim/bounce.hpp"
#include "sim/touchdown.hpp"

namespace regolith {

namespace {

// N: the force on the grain in slot i without gravity, from the grains and walls.
Vec3 contact_force(const Simulation& sim, std::size_t i) {
  const Particles& p = sim.grains;
  return p.force[i] - p.mass[i] * sim.settings().gravity;
}

// m: the centre of the grain in slot i, unwrapped across the faces of a periodic box.
Vec3 unwrapped_position(const Simulation& sim, std::size_t i) {
  return sim.settings().box.unwrapped(sim.grains.position[i], sim.grains.image[i]);
}

template <class T>
constexpr NumberType number_type_of() {
  static_assert(std::is_same_v<T, std::int64_t> || std::is_same_v<T, std::uint16_t> ||
                    std::is_same_v<T, double> || std::is_same_v<T, Vec3> ||
                    std::is_same_v<T, Image>,
                "no stored type for this element type");
  if constexpr (std::is_same_v<T, Image>) {
    return NumberType::kInt32;
  } else if constexpr (std::is_same_v<T, std::int64_t>) {
    return NumberType::kInt64;
  } else if constexpr (std::is_same_v<T, std::uint16_t>) {
    return NumberType::kUInt16;
  } else {
    return NumberType::kFloat64;
  }
}

// A per-grain field: one array of Particles, `member`; its shape and stored type follow from
// the array's element type.
template <auto member>
Recorder grain(const char* name, const char* unit, Sampling when, const char* meaning,
               Source source = Source::kGrains) {
  using T = typename std::remove_reference_t<decltype(std::declval<const Particles&>().*
                                                      member)>::value_type;
  return {name,
          unit,
          std::is_same_v<T, Vec3> || std::is_same_v<T, Image> ? Shape::kVector : Shape::kScalar,
          source,
          when,
          meaning,
          number_type_of<T>(),
          [](const Particles& p) {
            return FieldView{(p.*member).data(), (p.*member).size()};
          }};
}

using Ctx = const RecordContext&;
using Sampler = Sampled (*)(Ctx, std::size_t instance);

// A time-series quantity: one column per instance of its source.
Recorder row(const char* name, const char* unit, Shape shape, Source source, const char* meaning,
             Sampler sample) {
  return {name,    unit,  shape, source, Sampling::kRow, meaning, NumberType::kFloat64,
          nullptr, sample};
}

// A time-series count (contacts): stored as int64, printed as an integer in the CSV.
Recorder count(const char* name, Source source, const char* meaning, Sampler sample) {
  Recorder r = row(name, "1", Shape::kScalar, source, meaning, sample);
  r.type = NumberType::kInt64;
  return r;
}

// A sensor quantity: one dataset per sensor, a value per sample.
Recorder sensor(const char* name, const char* unit, const char* meaning,
                Sampled (*sample)(const ImuSample&)) {
  return {name,
          unit,
          Shape::kVector,
          Source::kSensor,
          Sampling::kSensorSample,
          meaning,
          NumberType::kFloat64,
          nullptr,
          nullptr,
          sample};
}

// A bounce probe's quantity: one value per contact phase, at the end of the run.
Recorder bounce(const char* name, const char* unit, Shape shape, const char* meaning,
                Sampled (*value)(const Bounce&)) {
  Recorder r{name, unit, shape, Source::kBounce, Sampling::kRunEnd, meaning};
  r.bounce = value;
  return r;
}

// A touchdown probe's summary quantity: one scalar per probe, at the end of the run.
Recorder summary(const char* name, const char* unit, const char* meaning,
                 double (*value)(const TouchdownSummary&), NumberType type = NumberType::kFloat64) {
  return {name,
          unit,
          Shape::kScalar,
          Source::kTouchdown,
          Sampling::kRunEnd,
          meaning,
          type,
          nullptr,
          nullptr,
          nullptr,
          value};
}

constexpr Shape kScalar = Shape::kScalar, kVector = Shape::kVector;

// The registry. Adding an output quantity is one entry here: a per-grain field names its
// Particles array, a time-series quantity says how one instance of its source is sampled.
std::vector<Recorder> make_registry() {
  using S = Source;
  const Sampling once = Sampling::kOnce, snapshot = Sampling::kSnapshot;
  return {
      grain<&Particles::id>("id", "1", once, "user-visible grain id"),
      grain<&Particles::radius>("radius", "m", once, "grain radius"),
      grain<&Particles::material>("material", "1", once, "index into /materials"),
      grain<&Particles::position>("position", "m", snapshot, "grain centre"),
      grain<&Particles::velocity>("velocity", "m/s", snapshot, "grain velocity"),
      grain<&Particles::spin>("spin", "rad/s", snapshot, "grain angular velocity"),
      grain<&Particles::image>("image", "1", snapshot,
                               "periods crossed along x, y, z: the unwrapped centre is position "
                               "+ image (hi - lo) along each periodic axis",
                               S::kPeriodicGrains),

      row("kinetic_energy", "J", kScalar, S::kRun,
          "translational + rotational kinetic energy of the grains and bodies",
          [](Ctx c, std::size_t) -> Sampled { return c.sim.kinetic_energy(); }),
      row("max_overlap_ratio", "1", kScalar, S::kRun,
          "largest overlap / smaller radius over all contacts",
          [](Ctx c, std::size_t) -> Sampled { return c.diag().max_overlap_ratio; }),
      count("contacts", S::kRun, "grain-grain contacts",
            [](Ctx c, std::size_t) -> Sampled { return double(c.diag().contacts); }),
      count("wall_contacts", S::kRun, "grain-wall contacts",
            [](Ctx c, std::size_t) -> Sampled { return double(c.diag().wall_contacts); }),

      row("wall_force", "N", kVector, S::kWall, "force of the grains on the wall",
          [](Ctx c, std::size_t w) -> Sampled { return c.diag().wall_force[w]; }),
      row("wall_torque", "N m", kVector, S::kWall, "torque of the grains about the wall origin",
          [](Ctx c, std::size_t w) -> Sampled { return c.diag().wall_torque[w]; }),

      row("body_position", "m", kVector, S::kBody, "centre of mass of the body",
          [](Ctx c, std::size_t b) -> Sampled { return c.bodies().com(b); }),
      row("body_orientation", "1", Shape::kQuaternion, S::kBody,
          "rotation of the body since t = 0, unit quaternion (w, x, y, z)",
          [](Ctx c, std::size_t b) -> Sampled {
            return Eigen::Quaterniond(c.bodies().rotation(b));
          }),
      row("body_velocity", "m/s", kVector, S::kBody, "velocity of the centre of mass",
          [](Ctx c, std::size_t b) -> Sampled { return c.bodies().velocity(b); }),
      row("body_spin", "rad/s", kVector, S::kBody, "angular velocity of the body",
          [](Ctx c, std::size_t b) -> Sampled { return c.bodies().spin(b); }),
      row("body_contact_force", "N", kVector, S::kBody,
          "force of the grains (and of planes that stop bodies) on the body",
          [](Ctx c, std::size_t b) -> Sampled { return c.diag().body_force[b]; }),
      row("body_contact_force_magnitude", "N", kScalar, S::kBody,
          "magnitude of the force of the grains on the body (the ground force)",
          [](Ctx c, std::size_t b) -> Sampled { return c.diag().body_force[b].norm(); }),
      count("body_contact_count", S::kBody,
            "grain contacts on the body's walls (a grain touching two walls, or a "
            "mesh at two features, counts twice)",
            [](Ctx c, std::size_t b) -> Sampled { return double(c.diag().body_contacts[b]); }),
      row("body_contact_torque", "N m", kVector, S::kBody,
          "torque of the grains on the body about its centre of mass",
          [](Ctx c, std::size_t b) -> Sampled { return c.diag().body_torque[b]; }),
      row("body_contact_acceleration", "m/s^2", kVector, S::kBody,
          "contact force / mass: the acceleration the grains give the body, without gravity "
          "(what an accelerometer at the centre of mass measures, less joints)",
          [](Ctx c, std::size_t b) -> Sampled {
            return Vec3(c.diag().body_force[b] / c.bodies().spec(b).mass);
          }),
      row("body_joint_force", "N", kVector, S::kBodyWithJoints, "force of the joints' force laws",
          [](Ctx c, std::size_t b) -> Sampled {
            const BodySpec& spec = c.bodies().spec(b);
            const Vec3 gravity =
                spec.gravity ? Vec3(spec.mass * c.sim.settings().gravity) : Vec3::Zero();
            const Vec3 thrust = c.bodies().thrust_force(b, c.sim.time());
            return Vec3(c.sim.body_force()[b] - c.diag().body_force[b] - gravity - thrust);
          }),
      row("body_floor_force", "N", kVector, S::kBodyWithFloors,
          "force of the planes that stop bodies on the body (part of body_contact_force)",
          [](Ctx c, std::size_t b) -> Sampled { return c.diag().body_floor_force[b]; }),
      row("body_floor_overlap", "m", kScalar, S::kBodyWithFloors,
          "depth of the body's deepest mesh vertex below a plane that stops it (negative: its "
          "height above the nearest such plane)",
          [](Ctx c, std::size_t b) -> Sampled {
            double d = -std::numeric_limits<double>::infinity();
            for (const FloorContact& fc : c.sim.floor_contacts())
              if (std::size_t(fc.body) == b) d = std::max(d, fc.overlap);
            return d;
          }),
      row("body_thrust_force", "N", kVector, S::kBodyWithThrusters,
          "force of the body's thrusters on now (world axes)",
          [](Ctx c, std::size_t b) -> Sampled { return c.bodies().thrust_force(b, c.sim.time()); }),
      row("body_thrust_torque", "N m", kVector, S::kBodyWithThrusters,
          "torque of the body's thrusters on now, about its centre of mass (world axes)",
          [](Ctx c, std::size_t b) -> Sampled {
            return c.bodies().thrust_torque(b, c.sim.time());
          }),

      row("joint_extension", "m", kScalar, S::kPrismaticJoint,
          "extension of the prismatic joint from its initial configuration",
          [](Ctx c, std::size_t j) -> Sampled { return c.bodies().extension(j); }),
      row("joint_force", "N", kScalar, S::kPrismaticJoint,
          "force of the joint's law on body b along the axis (+: pushes b away from a; -F on a); "
          "a locked hysteretic spring's is the load it carries",
          [](Ctx c, std::size_t j) -> Sampled { return c.bodies().joint_state(j).axial_force; }),
      row("joint_compression", "m", kScalar, S::kSpringJoint,
          "compression of the hysteretic spring, minus the extension (0 to its stroke)",
          [](Ctx c, std::size_t j) -> Sampled { return -c.bodies().extension(j); }),
      row("joint_branch", "1", kScalar, S::kSpringJoint,
          "branch of the hysteretic spring: +1 compressing, -1 extending, 0 locked (at rest)",
          [](Ctx c, std::size_t j) -> Sampled { return double(c.bodies().joint_state(j).branch); }),

      row("grain_position", "m", kVector, S::kNamedGrain,
          "centre of the grain (unwrapped across periodic faces)",
          [](Ctx c, std::size_t k) -> Sampled {
            return unwrapped_position(c.sim, c.named_slot(k));
          }),
      row("grain_velocity", "m/s", kVector, S::kNamedGrain, "velocity of the grain",
          [](Ctx c, std::size_t k) -> Sampled { return c.sim.grains.velocity[c.named_slot(k)]; }),
      row("grain_spin", "rad/s", kVector, S::kNamedGrain, "angular velocity of the grain",
          [](Ctx c, std::size_t k) -> Sampled { return c.sim.grains.spin[c.named_slot(k)]; }),
      row("grain_contact_force", "N", kVector, S::kNamedGrain,
          "contact force on the grain (no gravity): grains and walls",
          [](Ctx c, std::size_t k) -> Sampled { return contact_force(c.sim, c.named_slot(k)); }),

      row("penetration_depth", "m", kScalar, S::kProbe,
          "depth of the lowest point below the undisturbed bed surface",
          [](Ctx c, std::size_t k) -> Sampled { return penetration(c.sim, c.probes[k]); }),
      row("probe_position", "m", kVector, S::kGrainProbe,
          "centre of the grain (unwrapped across periodic faces)",
          [](Ctx c, std::size_t k) -> Sampled { return unwrapped_position(c.sim, c.slot(k)); }),
      row("probe_velocity", "m/s", kVector, S::kGrainProbe, "velocity of the grain",
          [](Ctx c, std::size_t k) -> Sampled { return c.sim.grains.velocity[c.slot(k)]; }),
      row("probe_contact_force", "N", kVector, S::kGrainProbe,
          "contact force on the grain (no gravity)",
          [](Ctx c, std::size_t k) -> Sampled { return contact_force(c.sim, c.slot(k)); }),

      sensor("delta_v", "m/s",
             "specific force integrated over the sample interval, sensor axes (errors applied)",
             [](const ImuSample& m) -> Sampled { return m.delta_v; }),
      sensor("delta_theta", "rad",
             "angular rate integrated over the sample interval, sensor axes (errors applied)",
             [](const ImuSample& m) -> Sampled { return m.delta_theta; }),
      sensor("specific_force", "m/s^2",
             "delta_v / interval: mean specific force at the mount (all but gravity), sensor axes",
             [](const ImuSample& m) -> Sampled { return m.specific_force; }),
      sensor("angular_rate", "rad/s", "delta_theta / interval: mean angular rate, sensor axes",
             [](const ImuSample& m) -> Sampled { return m.angular_rate; }),

      // thesis Sec. 3.5.1, 3.5.3 (Fig. 3.12, 3.13, 3.17, 3.18); definitions: docs/scenarios.md
      summary("max_penetration_depth", "m",
              "deepest the head's lowest point reached below the undisturbed bed surface, over "
              "every step",
              [](const TouchdownSummary& s) { return s.record.max_penetration; }),
      summary("max_penetration_time", "s", "when the head first reached that depth",
              [](const TouchdownSummary& s) { return s.record.max_penetration_time; }),
      summary("spring_compressed_time", "s",
              "time the arm's spring was compressed: dt summed over the steps that end with it "
              "moving on a branch or locked more than 1 nm from its free stop",
              [](const TouchdownSummary& s) { return s.record.compressed_time; }),
      summary("spacecraft_vertical_speed", "m/s",
              "z velocity of the spacecraft at the step nearest speed_time (+ up); NaN if the run "
              "ended before it",
              [](const TouchdownSummary& s) { return s.record.spacecraft_speed; }),
      summary("spacecraft_vertical_speed_time", "s", "time of that step",
              [](const TouchdownSummary& s) { return s.record.spacecraft_speed_time; }),
      summary("peak_ground_force", "N",
              "largest magnitude of the grains' force on the head, over every step",
              [](const TouchdownSummary& s) { return s.record.peak_force; }),
      summary("peak_ground_force_time", "s", "when the head first felt that force",
              [](const TouchdownSummary& s) { return s.record.peak_force_time; }),
      summary(
          "ejected_grains", "1",
          "bed grains whose centre lies above the undisturbed bed surface by more than the "
          "largest bed grain radius, at the end",
          [](const TouchdownSummary& s) { return double(s.ejected_grains); }, NumberType::kInt64),
      summary("bed_surface_height", "m",
              "z of the undisturbed bed surface under the head (the penetration probe's)",
              [](const TouchdownSummary& s) { return s.surface_z; }),

      // thesis Sec. 6.2.1 (eCOR); definitions: sim/bounce.hpp, docs/scenarios.md
      bounce("touch_time", "s", kScalar, "first step with contact force",
             [](const Bounce& b) -> Sampled { return b.touch_time; }),
      bounce("leave_time", "s", kScalar,
             "last step with contact force before it stayed zero for quiet_time (NaN: the run "
             "ended in contact)",
             [](const Bounce& b) -> Sampled { return b.leave_time; }),
      bounce("duration", "s", kScalar, "leave_time - touch_time",
             [](const Bounce& b) -> Sampled { return b.duration(); }),
      bounce("velocity_in", "m/s", kVector, "velocity of the centre of mass before first touch",
             [](const Bounce& b) -> Sampled { return b.velocity_in; }),
      bounce("spin_in", "rad/s", kVector, "angular velocity before first touch",
             [](const Bounce& b) -> Sampled { return b.spin_in; }),
      bounce("velocity_out", "m/s", kVector,
             "velocity of the centre of mass after the last contact",
             [](const Bounce& b) -> Sampled { return b.velocity_out; }),
      bounce("spin_out", "rad/s", kVector, "angular velocity after the last contact",
             [](const Bounce& b) -> Sampled { return b.spin_out; }),
      bounce("ecor_speed", "1", kScalar, "eCOR as the speed ratio |v_out| / |v_in|",
             [](const Bounce& b) -> Sampled { return b.speed_ratio(); }),
      bounce("ecor_normal", "1", kScalar,
             "normal eCOR -v_out.n / v_in.n, n against gravity (+z without)",
             [](const Bounce& b) -> Sampled { return b.normal_ratio; }),
      bounce("ecor_energy", "1", kScalar,
             "eCOR from the total kinetic energy, sqrt(E_out / E_in), E = M v^2/2 + w.I w/2",
             [](const Bounce& b) -> Sampled { return b.energy_ratio(); }),
      bounce("kinetic_energy_in", "J", kScalar, "E_in: translational + rotational",
             [](const Bounce& b) -> Sampled { return b.energy_in; }),
      bounce("kinetic_energy_out", "J", kScalar, "E_out: translational + rotational",
             [](const Bounce& b) -> Sampled { return b.energy_out; }),
      bounce("body_energy_loss", "J", kScalar,
             "the body's kinetic + potential energy before first touch less after the contact",
             [](const Bounce& b) -> Sampled { return b.body_energy_loss(); }),
      bounce("work_on_ground", "J", kScalar,
             "work the body did on the grains and planes: -integral of (F.v + T.w) dt of its "
             "contact force and torque over the phase",
             [](const Bounce& b) -> Sampled { return b.work_on_ground; }),
      bounce("grain_energy_gain", "J", kScalar,
             "the grains' kinetic + potential energy after the contact less at first touch",
             [](const Bounce& b) -> Sampled { return b.grain_energy_gain(); }),
      bounce("dissipated_or_stored", "J", kScalar,
             "work_on_ground - grain_energy_gain: dissipated in the contacts or held in their "
             "springs",
             [](const Bounce& b) -> Sampled { return b.work_on_ground - b.grain_energy_gain(); }),
      bounce("elastic_energy_gain", "J", kScalar,
             "elastic energy the grain-grain contacts hold after the contact less at first "
             "touch (1/2 k x^2 of the Hooke, tangential and sds rolling springs; NaN for other "
             "laws)",
             [](const Bounce& b) -> Sampled { return b.elastic_energy_gain(); }),
      bounce("dissipated", "J", kScalar,
             "work_on_ground - grain_energy_gain - elastic_energy_gain: dissipated by the "
             "contacts (or held by grain-wall contacts, not counted)",
             [](const Bounce& b) -> Sampled { return b.dissipated(); }),
      bounce("peak_force", "N", kScalar, "largest magnitude of the contact force on the body",
             [](const Bounce& b) -> Sampled { return b.peak_force; }),
      bounce("penetration", "m", kScalar,
             "deepest the body's lowest point went below its height at first touch",
             [](const Bounce& b) -> Sampled { return b.penetration; }),
      bounce("ejecta_count", "1", kScalar,
             "bed grains above the surface under the first touch by more than the largest bed "
             "radius, moving up, after the contact",
             [](const Bounce& b) -> Sampled { return b.ejecta_count; }),
      bounce("ejecta_mass", "kg", kScalar, "their mass",
             [](const Bounce& b) -> Sampled { return b.ejecta_mass; }),
      bounce("ejecta_mean_speed", "m/s", kScalar, "their mean speed",
             [](const Bounce& b) -> Sampled { return b.ejecta_mean_speed; }),
      bounce("ejecta_max_speed", "m/s", kScalar, "their largest speed",
             [](const Bounce& b) -> Sampled { return b.ejecta_max_speed; }),
  };
}

// What a source's instances are: its columns are grouped by family, each instance's together.
enum class Family { kGrains, kRun, kWall, kBody, kJoint, kNamedGrain, kProbe };

Family family_of(Source s) {
  switch (s) {
    case Source::kGrains:
    case Source::kPeriodicGrains:
      return Family::kGrains;
    case Source::kRun:
      return Family::kRun;
    case Source::kWall:
      return Family::kWall;
    case Source::kBody:
    case Source::kBodyWithJoints:
    case Source::kBodyWithThrusters:
    case Source::kBodyWithFloors:
      return Family::kBody;
    case Source::kPrismaticJoint:
    case Source::kSpringJoint:
      return Family::kJoint;
    case Source::kNamedGrain:
      return Family::kNamedGrain;
    case Source::kProbe:
    case Source::kGrainProbe:
    case Source::kSensor:  // not a time-series source
    case Source::kTouchdown:
    case Source::kBounce:
      break;
  }
  return Family::kProbe;
}

std::size_t members(Family f, Ctx c) {
  const RigidBodies* rb = c.sim.bodies();
  switch (f) {
    case Family::kRun:
      return 1;
    case Family::kWall:
      return c.sim.walls.size();
    case Family::kBody:
      return rb ? rb->size() : 0;
    case Family::kJoint:
      return rb ? rb->joints().size() : 0;
    case Family::kNamedGrain:
      return c.named.size();
    case Family::kProbe:
      return c.probes.size();
    case Family::kGrains:
      break;
  }
  return 0;
}

std::string member_name(Family f, Ctx c, std::size_t i) {
  switch (f) {
    case Family::kWall:
      return c.sim.walls[i].name;
    case Family::kBody:
      return c.bodies().spec(i).name;
    case Family::kJoint:
      return c.bodies().joints()[i].name;
    case Family::kNamedGrain:
      return c.named[i].name;
    case Family::kProbe:
      return c.probes[i].name;
    case Family::kRun:
    case Family::kGrains:
      break;
  }
  return "";
}

// Whether member i of the source's family is an instance of the source.
bool applies(Source s, Ctx c, std::size_t i) {
  switch (s) {
    case Source::kBodyWithJoints:
      return !c.bodies().joints().empty();
    case Source::kBodyWithThrusters: {
      const auto& t = c.bodies().thrusters();
      return std::any_of(t.begin(), t.end(),
                         [&](const ThrusterSpec& th) { return std::size_t(th.body) == i; });
    }
    case Source::kBodyWithFloors: {
      const auto& f = c.sim.floor_contacts();
      return std::any_of(f.begin(), f.end(),
                         [&](const FloorContact& fc) { return std::size_t(fc.body) == i; });
    }
    case Source::kPrismaticJoint:
      return c.bodies().joints()[i].kind == JointKind::kPrismatic;
    case Source::kSpringJoint:
      return c.bodies().joints()[i].law_kind == AxialLawKind::kHysteretic;
    case Source::kGrainProbe:
      return c.probes[i].body < 0;
    default:
      return true;
  }
}

const char* source_text(Source s) {
  switch (s) {
    case Source::kGrains:
      return "each grain";
    case Source::kPeriodicGrains:
      return "each grain, in a run with a periodic axis";
    case Source::kRun:
      return "the run";
    case Source::kWall:
      return "each wall NAME";
    case Source::kBody:
      return "each dynamic body NAME";
    case Source::kBodyWithJoints:
      return "each dynamic body NAME, in a run with joints";
    case Source::kBodyWithThrusters:
      return "each dynamic body NAME with thrusters";
    case Source::kBodyWithFloors:
      return "each dynamic body NAME with closed meshes, in a run with a plane that stops bodies";
    case Source::kPrismaticJoint:
      return "each prismatic joint NAME";
    case Source::kSpringJoint:
      return "each prismatic joint NAME with a hysteretic spring";
    case Source::kProbe:
      return "each probe NAME";
    case Source::kSensor:
      return "each sensor NAME";
    case Source::kTouchdown:
      return "each touchdown probe NAME";
    case Source::kBounce:
      return "each bounce probe NAME, one value per contact phase";
    case Source::kNamedGrain:
      return "each named grain NAME of [[grains.list]]";
    case Source::kGrainProbe:
      break;
  }
  return "each probe NAME of a grain";
}

const char* type_text(NumberType t) {
  switch (t) {
    case NumberType::kInt64:
      return "int64";
    case NumberType::kUInt16:
      return "uint16";
    case NumberType::kInt32:
      return "int32";
    case NumberType::kFloat64:
      break;
  }
  return "float64";
}

}  // namespace

double body_lowest_point(const Simulation& sim, int body) {
  double z = std::numeric_limits<double>::infinity();
  for (const Wall& w : sim.walls)
    if (w.body == body) z = std::min(z, w.lowest_z());
  return z;
}

double penetration(const Simulation& sim, const PenetrationProbe& p) {
  if (p.body >= 0) return p.surface_z - body_lowest_point(sim, p.body);
  const Particles& g = sim.grains;
  const std::size_t i = sim.slot_of(p.grain);
  const double low = g.position[i].z() - g.radius[i];
  return p.surface_z - low;
}

const std::vector<Recorder>& registered_recorders() {
  static const std::vector<Recorder> registry = make_registry();
  return registry;
}

std::vector<GrainField> grain_fields(bool periodic) {
  std::vector<GrainField> fields;
  for (const Recorder& r : registered_recorders())
    if (r.source == Source::kGrains || (periodic && r.source == Source::kPeriodicGrains))
      fields.push_back({r.name, r.unit, int(r.shape), r.type, r.sampling == Sampling::kSnapshot,
                        r.meaning, r.field});
  return fields;
}

std::vector<TimeSeriesColumn> sensor_columns() {
  std::vector<TimeSeriesColumn> columns;
  for (const Recorder& r : registered_recorders())
    if (r.source == Source::kSensor) columns.push_back({r.name, r.unit, int(r.shape), r.meaning});
  return columns;
}

std::vector<double> sensor_row(const ImuSample& sample) {
  std::vector<double> values;
  for (const Recorder& r : registered_recorders()) {
    if (r.source != Source::kSensor) continue;
    const Sampled v = r.sensor(sample);
    if (v.width != int(r.shape))
      throw std::logic_error(std::string("sensor recorder '") + r.name + "' gave " +
                             std::to_string(v.width) + " numbers, registered with " +
                             std::to_string(int(r.shape)));
    values.insert(values.end(), v.v.begin(), v.v.begin() + v.width);
  }
  return values;
}

SummaryGroup touchdown_summary(const std::string& probe, const TouchdownSummary& summary) {
  SummaryGroup g{
      probe,
      "touchdown",
      {},
      {{"head", summary.head}, {"spacecraft", summary.spacecraft}, {"joint", summary.joint}}};
  for (const Recorder& r : registered_recorders())
    if (r.source == Source::kTouchdown)
      g.values.push_back({r.name, r.unit, r.meaning, r.type, r.summary(summary), 0, 0, {}});
  return g;
}

SummaryGroup bounce_summary(const std::string& probe, const std::string& body,
                            const std::vector<Bounce>& bounces) {
  SummaryGroup g{probe, "bounce", {}, {{"body", body}}};
  for (const Recorder& r : registered_recorders()) {
    if (r.source != Source::kBounce) continue;
    SummaryValue v{r.name, r.unit, r.meaning, r.type, 0, int(r.shape), bounces.size(), {}};
    for (const Bounce& b : bounces) {
      const Sampled s = r.bounce(b);
      for (int c = 0; c < s.width; ++c) v.array.push_back(s.v[std::size_t(c)]);
    }
    g.values.push_back(std::move(v));
  }
  return g;
}

std::vector<SensorStream> sensor_streams(const Simulation& sim) {
  std::vector<SensorStream> streams;
  for (const Imu& imu : sim.sensors()) streams.push_back({imu.spec().name, sensor_columns(), ""});
  return streams;
}

TimeSeries::TimeSeries(const Simulation& sim, std::vector<PenetrationProbe> probes,
                       std::vector<NamedGrain> named)
    : sim_(sim), probes_(std::move(probes)), named_(std::move(named)) {
  const RecordContext c{sim_, probes_, named_};
  for (Family f : {Family::kRun, Family::kWall, Family::kBody, Family::kJoint, Family::kNamedGrain,
                   Family::kProbe})
    for (std::size_t i = 0; i < members(f, c); ++i)
      for (const Recorder& r : registered_recorders()) {
        if (r.sampling != Sampling::kRow || family_of(r.source) != f || !applies(r.source, c, i))
          continue;
        entries_.push_back({&r, i});
        const std::string name =
            f == Family::kRun ? r.name : std::string(r.name) + "/" + member_name(f, c, i);
        columns_.push_back({name, r.unit, int(r.shape), r.meaning, r.type});
        width_ += std::size_t(r.shape);
      }
}

std::vector<double> TimeSeries::row() const {
  const RecordContext c{sim_, probes_, named_};
  std::vector<double> values;
  values.reserve(width_);
  for (std::size_t k = 0; k < entries_.size(); ++k) {
    const Sampled s = entries_[k].recorder->sample(c, entries_[k].instance);
    if (s.width != columns_[k].width)
      throw std::logic_error("recorder '" + columns_[k].name + "' gave " + std::to_string(s.width) +
                             " numbers, registered with " + std::to_string(columns_[k].width));
    values.insert(values.end(), s.v.begin(), s.v.begin() + s.width);
  }
  return values;
}

std::string output_table() {
  std::ostringstream o;
  o << "| dataset | unit | shape | type | source | sampled | meaning |\n"
       "|---|---|---|---|---|---|---|\n";
  for (const Recorder& r : registered_recorders()) {
    const int w = int(r.shape);
    const std::string tail = w == 1 ? ")" : "," + std::to_string(w) + ")";
    std::string path, shape, when;
    if (r.sampling == Sampling::kOnce) {
      path = std::string("/grains/") + r.name;
      shape = "(N" + tail;
      when = "once, when the file is created";
    } else if (r.sampling == Sampling::kSnapshot) {
      path = std::string("/snapshots/") + r.name;
      shape = "(S,N" + tail;
      when = "every snapshot";
    } else if (r.sampling == Sampling::kRunEnd) {
      path = std::string("/summary/NAME/") + r.name;
      shape = r.source == Source::kBounce ? "(P" + tail : "()";  // a value per contact phase
      when = "once, at the end of the run";
    } else if (r.sampling == Sampling::kSensorSample) {
      path = std::string("/sensors/NAME/") + r.name;
      shape = "(K" + tail;
      when = "every sample, at the sensor's rate";
    } else {
      path = std::string("/timeseries/") + r.name + (r.source == Source::kRun ? "" : "/NAME");
      shape = "(T" + tail;
      when = "every row";
    }
    std::string meaning;  // ('|' escaped: it would end the table's cell)
    for (const char* m = r.meaning; *m; ++m)
      meaning += *m == '|' ? std::string("\\|") : std::string(1, *m);
    o << "| `" << path << "` | " << r.unit << " | " << shape << " | " << type_text(r.type) << " | "
      << source_text(r.source) << " | " << when << " | " << meaning << " |\n";
  }
  return o.str();
}

}  // namespace regolith
