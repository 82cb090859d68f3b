// Recorders: every quantity a run writes, registered once with its name, unit, shape, source
// and sampling (the list in recorders.cpp). From that one list follow the run file's per-grain
// fields (/grains, /snapshots) and time-series columns (/timeseries), the CSV columns, the XDMF
// attributes, and the table `regolith outputs` prints and docs/output.md carries (a test keeps
// them equal). A new output quantity (a joint branch, an IMU channel) is one more entry there.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "../io/run_output.hpp"
#include "../io/run_summary.hpp"
#include "simulation.hpp"

namespace regolith {

// What a recorder samples: one value per grain (a per-grain field), or one column for the run,
// or one column per wall, body, ... (named QUANTITY/NAME after it).
enum class Source {
  kGrains,
  kPeriodicGrains,  // each grain, in a run with a periodic axis
  kRun,
  kWall,
  kBody,
  kBodyWithJoints,     // each dynamic body, in a run with joints
  kBodyWithThrusters,  // each dynamic body that carries a thruster
  kBodyWithFloors,     // each dynamic body that a plane stops (sim/floor_contact.hpp)
  kPrismaticJoint,
  kSpringJoint,  // each prismatic joint with a hysteretic spring
  kProbe,
  kGrainProbe,  // each probe of a grain (not of a body)
  kNamedGrain,  // each [[grains.list]] grain with a name
  kSensor,      // each [[sensors]] entry, at the sensor's own rate
  kTouchdown,   // each touchdown probe, at the end of the run (sim/touchdown.hpp)
  kBounce,      // each contact phase of a bounce probe, at the end of the run (sim/bounce.hpp)
};

// When it is sampled: once, when the run file is created; with every snapshot
// (`output.snapshot_interval`); with every time-series row (`output.timeseries_interval`); with
// every sample a sensor closes (its `rate`); once, when the run ends (a probe's summary).
enum class Sampling { kOnce, kSnapshot, kRow, kSensorSample, kRunEnd };

enum class Shape { kScalar = 1, kVector = 3, kQuaternion = 4 };  // width: numbers per value

// Penetration of a named grain (an impactor) or body below the undisturbed bed surface.
struct PenetrationProbe {
  std::string name;
  std::int64_t grain = -1;  // grain id (its slot changes when the grains are re-sorted), or
  int body = -1;            // dynamic body
  double surface_z = 0;     // m, mean top of the 10 highest bed grains in the column under it
};

// m: height (z) of the lowest point of a body's walls (Wall::lowest_z).
double body_lowest_point(const Simulation& sim, int body);

// m: depth of the probe's lowest point below its bed surface (negative above it).
double penetration(const Simulation& sim, const PenetrationProbe& p);

struct TouchdownSummary;  // sim/touchdown.hpp
struct Bounce;            // sim/bounce.hpp

// A [[grains.list]] grain with a name (an impactor, an intruder), followed at row cadence.
struct NamedGrain {
  std::string name;
  std::int64_t grain = -1;  // grain id (its slot changes when the grains are re-sorted)
};

// What a time-series recorder reads.
struct RecordContext {
  const Simulation& sim;
  const std::vector<PenetrationProbe>& probes;
  const std::vector<NamedGrain>& named;
  const StepDiagnostics& diag() const { return sim.diagnostics(); }
  const RigidBodies& bodies() const { return *sim.bodies(); }  // only for body and joint sources
  std::size_t slot(std::size_t probe) const { return sim.slot_of(probes[probe].grain); }
  std::size_t named_slot(std::size_t k) const { return sim.slot_of(named[k].grain); }
};

// One sampled value: a scalar, a vector (x, y, z) or a quaternion (w, x, y, z).
struct Sampled {
  std::array<double, 4> v{};
  int width = 1;
  Sampled(double s) : v{s, 0, 0, 0}, width(1) {}
  Sampled(const Vec3& x) : v{x.x(), x.y(), x.z(), 0}, width(3) {}
  Sampled(const Eigen::Quaterniond& q) : v{q.w(), q.x(), q.y(), q.z()}, width(4) {}
};

struct Recorder {
  const char* name;  // dataset name; QUANTITY/NAME per instance for sources other than kRun
  const char* unit;  // SI; "1" for a dimensionless number, count or index
  Shape shape;
  Source source;
  Sampling sampling;
  const char* meaning;  // one line, stored as the dataset's description
  NumberType type = NumberType::kFloat64;
  FieldView (*field)(const Particles&) = nullptr;  // source kGrains: the values of every grain
  Sampled (*sample)(const RecordContext&, std::size_t instance) = nullptr;  // other sources
  Sampled (*sensor)(const ImuSample&) = nullptr;                            // source kSensor
  double (*summary)(const TouchdownSummary&) = nullptr;                     // source kTouchdown
  Sampled (*bounce)(const Bounce&) = nullptr;                               // source kBounce
};

// Every registered recorder, in output order.
const std::vector<Recorder>& registered_recorders();

// The per-grain recorders, as RunOutput writes them.
std::vector<GrainField> grain_fields(bool periodic = false);

// The sensor recorders' columns, the same for every sensor, and one sample's values in their
// order (vectors as 3 numbers).
std::vector<TimeSeriesColumn> sensor_columns();
std::vector<double> sensor_row(const ImuSample& sample);
// One stream per sensor of the simulation, as RunOutput writes them (/sensors/NAME, NAME_imu.csv).
std::vector<SensorStream> sensor_streams(const Simulation& sim);

// A touchdown probe's summary as the touchdown recorders write it (/summary/NAME), in their order.
SummaryGroup touchdown_summary(const std::string& probe, const TouchdownSummary& summary);
// A bounce probe's table as the bounce recorders write it (/summary/NAME: one array per
// quantity, a value per contact phase), in their order; body names the body.
SummaryGroup bounce_summary(const std::string& probe, const std::string& body,
                            const std::vector<Bounce>& bounces);

// The time series of one run: every row recorder once per instance of its source, grouped by
// what they describe (the run, then each wall, each body, each joint, each named grain, each
// probe).
class TimeSeries {
 public:
  TimeSeries(const Simulation& sim, std::vector<PenetrationProbe> probes,
             std::vector<NamedGrain> named = {});
  const std::vector<TimeSeriesColumn>& columns() const { return columns_; }
  // The current values, column by column (vectors as 3 numbers, quaternions as 4). Throws
  // std::logic_error if a recorder's value does not have its registered shape.
  std::vector<double> row() const;
  const std::vector<PenetrationProbe>& probes() const { return probes_; }

 private:
  struct Entry {
    const Recorder* recorder;
    std::size_t instance;
  };
  const Simulation& sim_;
  std::vector<PenetrationProbe> probes_;
  std::vector<NamedGrain> named_;
  std::vector<Entry> entries_;  // same order as columns_
  std::vector<TimeSeriesColumn> columns_;
  std::size_t width_ = 0;
};

// The registry as a Markdown table: printed by `regolith outputs`, and carried by
// docs/output.md (a test checks that they agree).
std::string output_table();

}  // namespace regolith
