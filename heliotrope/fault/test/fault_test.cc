// The injected faults on their own: what each kind does to a reading, a gyro sample and a
// cycle's pulses, when it acts, its label, and what it accepts.

#include "heliotrope/fault/fault.h"

#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "heliotrope/core/parameter_error.h"
#include "heliotrope/math/angles.h"

namespace heliotrope::fault {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Fault Cell(int index, Kind kind, double value = 0.0, double start_s = 10.0,
           double duration_s = kInf) {
  return {Component::kCell, index, kind, start_s, duration_s, value};
}

TEST(FaultTest, ActsFromItsStartForItsDuration) {
  const Fault f = Cell(1, Kind::kDead, 0.0, 10.0, 5.0);
  EXPECT_FALSE(f.ActiveAt(9.9));
  EXPECT_TRUE(f.ActiveAt(10.0));
  EXPECT_TRUE(f.ActiveAt(14.9));
  EXPECT_FALSE(f.ActiveAt(15.0));
  EXPECT_TRUE(Cell(1, Kind::kDead).ActiveAt(1e7));  // no duration: to the end
}

TEST(FaultTest, CellFaultsReplaceOrChangeTheirCellAlone) {
  const sensor::Currents ideal{0.3, 0.6, 0.0, 0.9};
  const std::array<double, 4> z{1.0, -2.0, 0.5, 3.0};
  const double i_max = 2.0;
  struct Expect {
    Fault fault;
    double at_cell, at_output;  // cell 2's current after each step
  };
  for (const Expect& e : {Expect{Cell(2, Kind::kDead), 0.6, 0.0},
                          Expect{Cell(2, Kind::kStuck, 0.25), 0.6, 0.5},
                          Expect{Cell(2, Kind::kStuckMax), 0.6, 2.0},
                          Expect{Cell(2, Kind::kScale, 1.5), 0.9, 0.9},
                          Expect{Cell(2, Kind::kScale, 5.0), 2.0, 2.0},       // saturates
                          Expect{Cell(2, Kind::kNoisy, 0.1), 0.2, 0.2},       // 0.6 + 0.2·(−2)
                          Expect{Cell(2, Kind::kNoisy, 0.5), 0.0, 0.0}}) {    // never negative
    SCOPED_TRACE(Label(e.fault));
    sensor::Currents c = ideal;
    const std::vector<Fault> faults{e.fault};
    ApplyCellFaultsAtCell(faults, 20.0, i_max, z, &c);
    EXPECT_DOUBLE_EQ(c[1], e.at_cell);
    ApplyCellFaultsAtOutput(faults, 20.0, i_max, &c);
    EXPECT_DOUBLE_EQ(c[1], e.at_output);
    for (int n : {0, 2, 3}) EXPECT_EQ(c[n], ideal[n]);
    c = ideal;  // before the start nothing changes
    ApplyCellFaultsAtCell(faults, 5.0, i_max, z, &c);
    ApplyCellFaultsAtOutput(faults, 5.0, i_max, &c);
    EXPECT_EQ(c, ideal);
  }
}

TEST(FaultTest, GyroFaultsActOnTheirAxes) {
  const Eigen::Vector3d held(0.1, 0.2, 0.3), fresh(1.0, 2.0, 3.0), z(1.0, -1.0, 2.0);
  const auto apply = [&](const Fault& f) {
    return ApplyGyroFaults(std::vector<Fault>{f}, 20.0, held, fresh, z);
  };
  EXPECT_EQ(apply({Component::kGyro, 2, Kind::kStuck, 10.0}), Eigen::Vector3d(1.0, 0.2, 3.0));
  EXPECT_EQ(apply({Component::kGyro, 0, Kind::kStuck, 10.0}), held);
  EXPECT_EQ(apply({Component::kGyro, 3, Kind::kBiasStep, 10.0, kInf, 0.5}),
            Eigen::Vector3d(1.0, 2.0, 3.5));
  EXPECT_EQ(apply({Component::kGyro, 0, Kind::kNoisy, 10.0, kInf, 0.5}),
            Eigen::Vector3d(1.5, 1.5, 4.0));
  // A stuck axis stays frozen whatever else acts on it.
  const std::vector<Fault> both{{Component::kGyro, 1, Kind::kBiasStep, 0.0, kInf, 0.5},
                                {Component::kGyro, 1, Kind::kStuck, 0.0}};
  EXPECT_EQ(ApplyGyroFaults(both, 20.0, held, fresh, z).x(), 0.1);
  EXPECT_EQ(ApplyGyroFaults(both, 20.0, held, fresh, z).y(), 2.0);
}

TEST(FaultTest, ThrusterFaultsEditTheCyclesPulses) {
  std::array<dynamics::Pulse, dynamics::kMaxPulses> pulses{};
  const auto reset = [&] {
    pulses[0] = {.thruster = 0, .start_s = 0.0, .end_s = 0.05};
    pulses[1] = {.thruster = 3, .start_s = 0.0, .end_s = 0.02};
    return 2;
  };
  const auto apply = [&](const Fault& f, int n) {
    ApplyThrusterFaults(std::vector<Fault>{f}, 20.0, 0.1, pulses, &n);
    return n;
  };
  int n = apply({Component::kThruster, 1, Kind::kStuckOff, 10.0}, reset());
  ASSERT_EQ(n, 1);
  EXPECT_EQ(pulses[0].thruster, 3);
  n = apply({Component::kThruster, 4, Kind::kStuckOn, 10.0}, reset());
  ASSERT_EQ(n, 2);  // the commanded pulse becomes the whole cycle
  EXPECT_EQ(pulses[1].end_s, 0.1);
  n = apply({Component::kThruster, 7, Kind::kStuckOn, 10.0}, reset());
  ASSERT_EQ(n, 3);  // an uncommanded thruster is added
  EXPECT_EQ(pulses[2].thruster, 6);
  EXPECT_EQ(pulses[2].start_s, 0.0);
  EXPECT_EQ(pulses[2].end_s, 0.1);
  n = apply({Component::kThruster, 1, Kind::kScale, 10.0, kInf, 0.25}, reset());
  EXPECT_EQ(pulses[0].gain, 0.25);
  EXPECT_EQ(pulses[1].gain, 1.0);
  n = apply({Component::kThruster, 1, Kind::kStuckOff, 30.0}, reset());  // not yet
  EXPECT_EQ(n, 2);
}

// Every thruster stuck on: one pulse each, never more than the buffer holds.
TEST(FaultTest, EveryThrusterStuckOnFillsTheBufferOnce) {
  std::vector<Fault> faults;
  for (int k = 1; k <= dynamics::kMaxThrusters; ++k) {
    faults.push_back({Component::kThruster, k, Kind::kStuckOn, 0.0});
  }
  std::array<dynamics::Pulse, dynamics::kMaxPulses> pulses{};
  pulses[0] = {.thruster = 5, .start_s = 0.0, .end_s = 0.02};
  int n = 1;
  ApplyThrusterFaults(faults, 0.0, 0.1, pulses, &n);
  EXPECT_EQ(n, dynamics::kMaxThrusters);
}

TEST(FaultTest, LabelsReadBackAsTheyWereWritten) {
  const std::vector<Fault> faults{Cell(2, Kind::kStuck, 0.5, 35.2),
                                  {Component::kThruster, 12, Kind::kStuckOn, 10.0, 5.0},
                                  {Component::kGyro, 0, Kind::kBiasStep, 0.0}};
  EXPECT_EQ(Labels(faults), "cell2:stuck@35.2;thruster12:stuck_on@10+5;gyro0:bias_step@0");
  const auto back = ParseLabels(Labels(faults));
  ASSERT_TRUE(back);
  ASSERT_EQ(back->size(), 3U);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(Label((*back)[i]), Label(faults[i]));
  }
  EXPECT_EQ(Labels({}), "none");
  EXPECT_TRUE(ParseLabels("none")->empty());
  for (const char* bad : {"", "cell:dead@1", "cell2:dead", "cell2:stuck_on@1", "pump1:dead@1",
                          "cell2:dead@x", "cell2:dead@1;", "cell2:dead@-1", "cell2:dead@1+0",
                          "cell2:dead@1,2", "none;cell2:dead@1"}) {
    EXPECT_FALSE(ParseLabels(bad)) << bad;
  }
}

RC_GTEST_PROP(FaultTest, AnyLabelReadsBack, ()) {
  const auto classes = AllClasses();
  const FaultClass c = *rc::gen::elementOf(classes);
  Fault f;
  f.component = c.component;
  f.kind = c.kind;
  f.index = *rc::gen::inRange(0, 25);
  f.start_s = *rc::gen::map(rc::gen::inRange(0, 100000000), [](int v) { return v * 0.1; });
  if (*rc::gen::arbitrary<bool>()) f.duration_s = *rc::gen::inRange(1, 1000000) * 0.01;
  const auto back = ParseLabel(Label(f));
  RC_ASSERT(back.has_value());
  RC_ASSERT(back->component == f.component && back->kind == f.kind && back->index == f.index);
  RC_ASSERT(back->start_s == f.start_s);
  RC_ASSERT(back->duration_s == f.duration_s);
}

TEST(FaultTest, ClassesNameEveryKindOnce) {
  const auto classes = AllClasses();
  EXPECT_EQ(classes.size(), 11U);
  for (const FaultClass& c : classes) {
    const auto back = ParseClass(ClassName(c));
    ASSERT_TRUE(back) << ClassName(c);
    EXPECT_EQ(back->component, c.component);
    EXPECT_EQ(back->kind, c.kind);
  }
  EXPECT_FALSE(ParseClass("thruster:dead"));
  EXPECT_FALSE(ParseClass("gyro:stuck_max"));
  EXPECT_FALSE(ParseClass("cell"));
}

TEST(FaultTest, ValidationNamesTheFieldAndWhatIsAllowed) {
  const auto field_of = [](const Fault& f) {
    try {
      ValidateFault(f, 12, 1e7);
    } catch (const ParameterError& error) {
      return error.field();
    }
    return std::string("ok");
  };
  EXPECT_EQ(field_of(Cell(4, Kind::kDead)), "ok");
  EXPECT_EQ(field_of(Cell(5, Kind::kDead)), "index");
  EXPECT_EQ(field_of(Cell(0, Kind::kDead)), "index");
  EXPECT_EQ(field_of({Component::kThruster, 13, Kind::kStuckOn, 0.0}), "index");
  EXPECT_EQ(field_of({Component::kThruster, 12, Kind::kStuckOn, 0.0}), "ok");
  EXPECT_EQ(field_of({Component::kGyro, 0, Kind::kStuck, 0.0}), "ok");
  EXPECT_EQ(field_of({Component::kGyro, 4, Kind::kStuck, 0.0}), "index");
  EXPECT_EQ(field_of({Component::kGyro, 1, Kind::kDead, 0.0}), "kind");
  EXPECT_EQ(field_of(Cell(1, Kind::kStuck, 1.5)), "value");
  EXPECT_EQ(field_of(Cell(1, Kind::kDead, 0.5)), "value");  // takes no value
  EXPECT_EQ(field_of(Cell(1, Kind::kScale, std::nan(""))), "value");
  EXPECT_EQ(field_of(Cell(1, Kind::kDead, 0.0, -1.0)), "start_s");
  EXPECT_EQ(field_of(Cell(1, Kind::kDead, 0.0, 1.0, 0.0)), "duration_s");
  EXPECT_EQ(field_of(Cell(1, Kind::kDead, 0.0, 1.0, std::nan(""))), "duration_s");
  EXPECT_EQ(field_of({Component::kGyro, 1, Kind::kBiasStep, 0.0, kInf, -7.0}), "value");
  EXPECT_EQ(field_of({Component::kGyro, 1, Kind::kBiasStep, 0.0, kInf, -6.0}), "ok");
}

}  // namespace
}  // namespace heliotrope::fault
