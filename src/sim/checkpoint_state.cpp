#include "sim/checkpoint_state.hpp"

#include "io/checkpoint.hpp"

namespace regolith {

void BodyRecord::serialize(StateArchive& ar) {
  motion.serialize(ar);
  ar.field("force", force, "N");
  ar.field("torque", torque, "N m");
  ar.field("contact_force", contact_force, "N");
  ar.field("contact_torque", contact_torque, "N m");
  ar.field("position_at_rebuild", com_at_rebuild, "m");
  ar.field("rotation_at_rebuild", rotation_at_rebuild, "1");
  // (absent without a plane that stops bodies, and in checkpoints written before them)
  if (ar.reading() ? ar.has("floor_contacts") : !floor_history.empty()) {
    ArchiveGroup g(ar, "floor_contacts");
    serialize_history(ar, floor_history);
  }
}

void CheckpointState::serialize(StateArchive& ar) {
  ar.field("time", time, "s");
  ar.field("step", step, "1");
  ar.field("scenario", scenario_toml);
  std::int64_t thread_count = threads;
  ar.field("threads", thread_count, "1");
  threads = int(thread_count);
  if (!ar.reading() || ar.has("last_grain_speed"))
    ar.field("last_grain_speed", last_grain_speed, "m/s");
  if (ar.reading() ? ar.has("skipping") : skipping) {
    std::int64_t on = skipping;
    ar.field("skipping", on, "1");
    skipping = on != 0;
  }
  if (ar.reading() ? ar.has("skip_fliers") : !skip_fliers.empty())
    ar.field("skip_fliers", skip_fliers, "1");
  if (ar.reading() ? ar.has("bed_refreshes") : has_fresh_bed) {
    has_fresh_bed = true;
    ar.field("fresh_bed_touch", fresh_bed_touch, "m");
    ar.field("bed_refreshes", bed_refreshes, "1");
  }
  if (ar.reading() ? ar.has("periodic_lo") : has_box) {
    has_box = true;
    ar.field("periodic_lo", box_lo, "m");
    ar.field("periodic_hi", box_hi, "m");
  }
  if (ar.reading() ? ar.has("fingerprint") : !fingerprint.parts.empty()) {
    ArchiveGroup g(ar, "fingerprint");
    fingerprint.serialize(ar);
  }
  {
    ArchiveGroup g(ar, "grains");
    particles.serialize(ar);
  }
  {
    ArchiveGroup g(ar, "lists");
    ar.field("skin", skin, "m");
    ar.field("last_rebuild_time", last_rebuild_time, "s");
    ar.field("wall_list_drift", wall_list_drift, "m");
    {
      ArchiveGroup p(ar, "pairs");
      pairs.serialize(ar);
    }
    serialize_named(ar, "walls", walls);
    serialize_named(ar, "meshes", meshes);
    serialize_named(ar, "groups", groups);
  }
  serialize_named(ar, "bodies", bodies);
  serialize_named(ar, "joints", joints);
  // a checkpoint written before the sensors existed has no group: its sensors start afresh
  if (!ar.reading() || ar.has("sensors")) serialize_named(ar, "sensors", sensors);
  // nor one written before the touchdown probe: its record starts afresh (run.cpp warns)
  if (!ar.reading() || ar.has("probes")) serialize_named(ar, "probes", probes);
  if (!ar.reading() || ar.has("bounce_probes")) serialize_named(ar, "bounce_probes", bounce_probes);
}

void write_checkpoint(const std::filesystem::path& path, const CheckpointState& state) {
  // serialize() only reads the fields when the archive writes
  write_checkpoint_file(
      path, [&](StateArchive& ar) { const_cast<CheckpointState&>(state).serialize(ar); });
}

CheckpointState read_checkpoint(const std::filesystem::path& path) {
  CheckpointState state;
  read_checkpoint_file(path, [&](StateArchive& ar) { state.serialize(ar); });
  return state;
}

}  // namespace regolith
