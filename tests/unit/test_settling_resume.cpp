// A bed settling for grains.bed.save is saved beside it as NAME.settling.h5, now and then and when
// the command is interrupted, and the same scenario run again goes on from there
// (docs/scenarios.md "Settling the bed and the saved-bed cache"): the bed it ends with is the one
// an uninterrupted settling gives, bit for bit, whether it was cut short while settling on the
// softer spring, while unloading on it or while relaxing on the run's, by a signal or by a crash.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>

#include "../support/scenario_file.hpp"
#include "../support/small_glass_bed.hpp"
#include "core/error.hpp"
#include "io/scenario_reader.hpp"
#include "sim/checkpoint_state.hpp"
#include "sim/setup.hpp"

namespace regolith {
namespace {

namespace fs = std::filesystem;

// the small glass bed of tests/unit/test_bed_relaxation.cpp, saved to `save`, its settling saved
// every `checkpoint_wall_interval` s of wall time, with `settle` added to its settle table
std::string bed_scenario(const fs::path& save, double checkpoint_wall_interval,
                         const std::string& settle, const std::string& size = "") {
  std::string text = testing::kSmallGlassBed;
  const std::string seed = "seed = 3\n";
  text.replace(text.find(seed), seed.size(), seed + "save = \"" + save.string() + "\"\n");
  const std::string f = "settle = { ";
  text.replace(text.find(f), f.size(), f + settle);
  if (!size.empty()) {
    const std::string mono = "size = { type = \"mono\", radius = 1e-3 }";
    text.replace(text.find(mono), mono.size(), size);
  }
  return text + "[output]\ncheckpoint_wall_interval = " + std::to_string(checkpoint_wall_interval) +
         "\n";
}

// every grain's position and velocity the same to the last bit
void expect_same_bed(const Particles& a, const Particles& b) {
  ASSERT_EQ(a.size(), b.size());
  std::size_t differing = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a.id[i] != b.id[i] || a.position[i] != b.position[i] || a.velocity[i] != b.velocity[i])
      ++differing;
  EXPECT_EQ(differing, 0u) << "of " << a.size() << " grains";
}

// A progress callback that throws `E` at its `n`th call in the given phase.
template <typename E>
SettleProgress stop_at(int n, SettlePhase in, E e) {
  auto calls = std::make_shared<int>(0);
  return [=](SettlePhase phase, double, double, long long, double, double) {
    if (phase == in && ++*calls == n) throw e;
  };
}

class SettlingResume : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("regolith_settling_resume_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // The bed's grains settled into dir/NAME/bed.h5 (resuming a settling file there, if any).
  Particles settled(const std::string& name, double interval, const SettleProgress& progress) {
    const fs::path save = dir_ / name / "bed.h5";
    Scenario s = load_scenario(
        testing::ScenarioFile("settling_" + name, bed_scenario(save, interval, settle_, size_)),
        {});
    return build_setup(s, 1, progress).sim->grains;
  }
  // The same, and what it printed on stderr (the "resuming ..." line).
  Particles settled_saying(const std::string& name, std::string& err) {
    ::testing::internal::CaptureStderr();
    Particles p = settled(name, 300, {});
    err = ::testing::internal::GetCapturedStderr();
    return p;
  }
  // The bed settled straight through, and the same bed cut short by SIGTERM at the `n`th
  // progress call of `phase` and then run again: the second run says it resumes the bed's `what`
  // from the settling file, ends with the straight bed bit for bit, and removes that file.
  void expect_cut_and_resumed_is_straight(SettlePhase phase, int n, const std::string& what) {
    const Particles reference = settled("reference", 300, {});
    const fs::path settling = dir_ / "cut" / "bed.settling.h5";
    try {
      settled("cut", 300, stop_at(n, phase, Interrupted{15, {}}));
      FAIL() << "the " << what << " was not interrupted";
    } catch (const Interrupted& i) {
      EXPECT_EQ(i.saved, settling.string());
    }
    ASSERT_TRUE(fs::exists(settling));
    std::string err;
    const Particles resumed = settled_saying("cut", err);
    EXPECT_NE(err.find("resuming the bed's " + what + " from " + settling.string()),
              std::string::npos)
        << err;
    expect_same_bed(resumed, reference);
    EXPECT_FALSE(fs::exists(settling));
  }
  fs::path dir_;
  std::string settle_;  // keys added to the bed's settle table
  std::string size_;    // another size distribution for the bed, if not empty
};

TEST_F(SettlingResume, InterruptedWhileSettlingTheSameCommandEndsWithTheSameBed) {
  const Particles reference = settled("reference", 300, {});
  const fs::path save = dir_ / "cut" / "bed.h5";
  const fs::path settling = dir_ / "cut" / "bed.settling.h5";
  try {
    settled("cut", 300,
            stop_at(60, SettlePhase::kSettling, Interrupted{2, {}}));  // at t = 0.06 s of settling
    FAIL() << "the settling was not interrupted";
  } catch (const Interrupted& i) {
    EXPECT_EQ(i.saved, settling.string());
  }
  ASSERT_TRUE(fs::exists(settling));
  EXPECT_FALSE(fs::exists(save));
  EXPECT_NEAR(read_checkpoint(settling).time, 0.06, 1e-3);
  std::string err;
  const Particles resumed = settled_saying("cut", err);
  EXPECT_NE(err.find("resuming the bed's settling from " + settling.string()), std::string::npos)
      << err;
  expect_same_bed(resumed, reference);
  EXPECT_TRUE(fs::exists(save));
  EXPECT_FALSE(fs::exists(settling)) << "the settling file outlives the saved bed";
}

// With a kinetic-energy target 1e-14 J the relaxation takes several checks (at the default
// target, 1e-11 J, the unloaded bed is at rest at the first).
TEST_F(SettlingResume, InterruptedWhileRelaxingTheSameCommandEndsWithTheSameBed) {
  settle_ = "ke_per_grain = 1e-14, ";
  expect_cut_and_resumed_is_straight(SettlePhase::kRelaxing, 2, "relaxation");
}

// The unloading (gravity ramped on the soft spring) resumes at its step, with that step's gravity.
TEST_F(SettlingResume, InterruptedWhileUnloadingTheSameCommandEndsWithTheSameBed) {
  expect_cut_and_resumed_is_straight(SettlePhase::kUnloading, 2, "unloading");
}

// Grains of several sizes. (The means that set the unloading's ramp and drag are summed in id
// order, which the re-sorting while a bed settles cannot change; on this small bed the sums in
// memory order came out the same, measured, so the test does not tell the two apart.)
TEST_F(SettlingResume, MixedSizesInterruptedWhileUnloadingEndWithTheSameBed) {
  size_ = "size = { type = \"normal\", mean = 1e-3, sigma = 1e-4, cutoff_sigmas = 2.0 }";
  expect_cut_and_resumed_is_straight(SettlePhase::kUnloading, 2, "unloading");
}

// A crash leaves no chance to save: what the last save on the wall clock holds is resumed
// (checkpoint_wall_interval = 0.001 s: a save at almost every check).
TEST_F(SettlingResume, CrashedWhileSettlingTheLastTimedSaveIsResumed) {
  const Particles reference = settled("reference", 300, {});
  const fs::path settling = dir_ / "crash" / "bed.settling.h5";
  EXPECT_THROW(
      settled("crash", 0.001, stop_at(80, SettlePhase::kSettling, std::runtime_error("crash"))),
      std::runtime_error);
  ASSERT_TRUE(fs::exists(settling));
  const double t = read_checkpoint(settling).time;
  EXPECT_GT(t, 0.0);
  EXPECT_LT(t, 0.08 + 1e-9);
  std::string err;
  const Particles resumed = settled_saying("crash", err);
  EXPECT_NE(err.find("resuming the bed's settling"), std::string::npos) << err;
  expect_same_bed(resumed, reference);
}

// A settling file of another bed (here: another seed) is not resumed.
TEST_F(SettlingResume, SettlingFileOfAnotherBedIsNotResumed) {
  const fs::path save = dir_ / "other" / "bed.h5";
  const fs::path settling = dir_ / "other" / "bed.settling.h5";
  try {
    settled("other", 300, stop_at(40, SettlePhase::kSettling, Interrupted{2, {}}));
  } catch (const Interrupted&) {
  }
  ASSERT_TRUE(fs::exists(settling));
  // seed 4's bed does not meet the relaxation's force criterion: its relaxation stops at 0.01 s
  const auto seed4 = [](std::string text) {
    text.replace(text.find("seed = 3"), 8, "seed = 4");
    text.replace(text.find("settle = { "), 11, "settle = { relax_time_max = 0.01, ");
    return text;
  };
  const std::string text = seed4(bed_scenario(save, 300, settle_));
  Scenario s = load_scenario(testing::ScenarioFile("settling_other4", text), {});
  ::testing::internal::CaptureStderr();
  const Particles other = build_setup(s, 1, {}).sim->grains;
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("holds the settling of another bed"), std::string::npos) << err;
  EXPECT_EQ(err.find("resuming"), std::string::npos) << err;
  // and it is the bed of seed 4 from the start
  const Particles fresh4 = [&] {
    Scenario s4 = load_scenario(
        testing::ScenarioFile("settling_fresh4",
                              seed4(bed_scenario(dir_ / "fresh4" / "bed.h5", 300, settle_))),
        {});
    return build_setup(s4, 1, {}).sim->grains;
  }();
  expect_same_bed(other, fresh4);
}

}  // namespace
}  // namespace regolith
