// SPDX-License-Identifier: MIT
#include "fsd/mission/as_state_machine.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "alloc_counter.hpp"

namespace {

using namespace fsd::mission;

AsInputs inputs(double t, unsigned bits) {
  AsInputs in;
  in.t_s = t;
  in.asms_on = bits & 1u;
  in.ebs_armed = bits & 2u;
  in.mission_selected = bits & 4u;
  in.go = bits & 8u;
  in.emergency = bits & 16u;
  in.mission_finished = bits & 32u;
  in.standstill = bits & 64u;
  return in;
}
constexpr unsigned kAllInputs = 128;

AsInputs armed(double t) {
  AsInputs in;
  in.t_s = t;
  in.asms_on = in.ebs_armed = in.mission_selected = in.standstill = true;
  return in;
}

// Drives a fresh machine into `s`, entered at t = 10 s; returns it.
AsStateMachine reach(AsState s) {
  AsStateMachine m;
  if (s == AsState::off) {
    (void)m.step(inputs(10.0, 0));
    return m;
  }
  (void)m.step(armed(0.0));  // -> ready at t = 0
  if (s == AsState::ready) {
    // Re-enter Ready at t = 10 s (off and back on).
    AsInputs off = armed(9.0);
    off.asms_on = false;
    (void)m.step(off);
    (void)m.step(armed(10.0));
    return m;
  }
  AsInputs go = armed(10.0);
  go.go = true;
  (void)m.step(go);  // -> driving at t = 10
  if (s == AsState::driving) return m;
  if (s == AsState::finished) {
    AsStateMachine f;
    (void)f.step(armed(0.0));
    AsInputs g = armed(6.0);
    g.go = true;
    (void)f.step(g);
    AsInputs done = armed(10.0);
    done.mission_finished = true;
    (void)f.step(done);
    return f;
  }
  AsInputs e = armed(10.0);
  e.emergency = true;
  (void)m.step(e);  // -> emergency at t = 10
  return m;
}

// The rules, written as one predicate per transition (independent of the switch in the
// implementation): the state after one step from `s`, `dt_in_state` after entering it.
AsState expected_next(AsState s, const AsInputs& in, double dt_in_state) {
  const bool disarm = !in.asms_on || !in.ebs_armed || !in.mission_selected;
  switch (s) {
    case AsState::off: return !disarm && !in.emergency ? AsState::ready : AsState::off;
    case AsState::ready:
      if (in.emergency) return AsState::emergency;
      if (disarm) return AsState::off;
      return in.go && dt_in_state >= 5.0 ? AsState::driving : AsState::ready;
    case AsState::driving:
      if (in.emergency || !in.asms_on || !in.ebs_armed) return AsState::emergency;
      return in.mission_finished && in.standstill ? AsState::finished : AsState::driving;
    case AsState::emergency: return !in.asms_on && in.standstill ? AsState::off : AsState::emergency;
    case AsState::finished:
      if (in.emergency) return AsState::emergency;
      return !in.asms_on ? AsState::off : AsState::finished;
  }
  return s;
}

TEST(AsStateMachine, EveryStateInputPair) {
  int checked = 0;
  for (int si = 0; si < kAsStateCount; ++si) {
    const auto s = static_cast<AsState>(si);
    for (double dt : {1.0, 6.0}) {  // before and after the 5 s / 3 s thresholds
      for (unsigned bits = 0; bits < kAllInputs; ++bits) {
        AsStateMachine m = reach(s);
        ASSERT_EQ(m.state(), s);
        const AsInputs in = inputs(10.0 + dt, bits);
        const AsOutputs o = m.step(in);
        const AsState want = expected_next(s, in, dt);
        EXPECT_EQ(o.state, want) << to_string(s) << " bits " << bits << " dt " << dt;
        EXPECT_EQ(o.assi, assi_for(o.state));
        EXPECT_EQ(o.trigger_ebs, o.state == AsState::emergency);
        EXPECT_EQ(o.status, AsStepStatus::ok);
        EXPECT_NE(std::string(o.reason), "");
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, 5 * 2 * 128);
}

TEST(AsStateMachine, RulesTimeline) {
  AsStateMachine m;
  EXPECT_EQ(m.step(inputs(0.0, 0)).assi, Assi::off);
  AsOutputs o = m.step(armed(1.0));
  EXPECT_EQ(o.state, AsState::ready);
  EXPECT_EQ(o.assi, Assi::yellow_continuous);
  EXPECT_TRUE(o.hold_brakes);
  AsInputs go = armed(5.99);
  go.go = true;
  o = m.step(go);
  EXPECT_EQ(o.state, AsState::ready) << "Go 4.99 s after Ready must be ignored";
  EXPECT_STREQ(o.reason, "Go ignored: not yet ready_min_s in Ready");
  go.t_s = 6.0;
  o = m.step(go);
  EXPECT_EQ(o.state, AsState::driving);
  EXPECT_EQ(o.assi, Assi::yellow_flashing);
  EXPECT_FALSE(o.may_move);
  AsInputs drive = armed(8.99);
  drive.standstill = false;
  EXPECT_FALSE(m.step(drive).may_move) << "no motion within 3 s of Driving";
  drive.t_s = 9.0;
  o = m.step(drive);
  EXPECT_TRUE(o.may_move);
  EXPECT_FALSE(o.hold_brakes);
  drive.t_s = 60.0;
  drive.mission_finished = true;
  EXPECT_EQ(m.step(drive).state, AsState::driving) << "finished but still rolling";
  drive.t_s = 65.0;
  drive.standstill = true;
  o = m.step(drive);
  EXPECT_EQ(o.state, AsState::finished);
  EXPECT_EQ(o.assi, Assi::blue_continuous);
  AsInputs off = armed(70.0);
  off.asms_on = false;
  EXPECT_EQ(m.step(off).state, AsState::off);
}

TEST(AsStateMachine, EmergencyIsLatched) {
  AsStateMachine m = reach(AsState::emergency);
  // The emergency signal clears, Go comes, the mission finishes: still Emergency.
  for (unsigned bits = 0; bits < kAllInputs; ++bits) {
    const AsInputs in = inputs(20.0 + bits, bits);
    if (!in.asms_on && in.standstill) continue;  // the reset
    const AsOutputs o = m.step(in);
    ASSERT_EQ(o.state, AsState::emergency) << bits;
    EXPECT_TRUE(o.trigger_ebs);
    EXPECT_EQ(o.assi, Assi::blue_flashing);
  }
  AsInputs rolling = inputs(200.0, 0);  // ASMS off but still moving: no reset
  EXPECT_EQ(m.step(rolling).state, AsState::emergency);
  rolling.standstill = true;
  EXPECT_EQ(m.step(rolling).state, AsState::off);
}

TEST(AsStateMachine, BadTimeLeavesTheStateAlone) {
  AsStateMachine m = reach(AsState::driving);
  AsInputs in = armed(std::numeric_limits<double>::quiet_NaN());
  in.emergency = true;
  AsOutputs o = m.step(in);
  EXPECT_EQ(o.status, AsStepStatus::time_not_finite);
  EXPECT_EQ(o.state, AsState::driving);
  in.t_s = 5.0;  // entered Driving at 10 s
  o = m.step(in);
  EXPECT_EQ(o.status, AsStepStatus::time_went_backwards);
  EXPECT_EQ(o.state, AsState::driving);
  in.t_s = 11.0;
  EXPECT_EQ(m.step(in).state, AsState::emergency);
}

TEST(AsStateMachine, OptionsAreChecked) {
  std::string why;
  AsStateMachineOptions o;
  EXPECT_TRUE(o.valid(&why));
  o.ready_min_s = -1;
  EXPECT_FALSE(o.valid(&why));
  EXPECT_EQ(why, "ready_min_s must be finite and >= 0");
  o = {};
  o.driving_hold_s = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(o.valid(&why));
  EXPECT_EQ(why, "driving_hold_s must be finite and >= 0");
  // Invalid options are an error naming the field, never a machine running on defaults.
  const auto refused = AsStateMachine::create(o);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().code(), fsd::StatusCode::invalid_argument);
  EXPECT_NE(refused.error().message().find("driving_hold_s"), std::string::npos) << refused.error().message();
  o = {};
  o.ready_min_s = 7.0;
  const auto made = AsStateMachine::create(o);
  ASSERT_TRUE(made) << made.error().message();
  EXPECT_EQ(made->options().ready_min_s, 7.0);
  EXPECT_EQ(to_string(static_cast<AsState>(200)), "invalid");
  EXPECT_EQ(assi_for(static_cast<AsState>(200)), Assi::blue_flashing);
}

// 10^6 random steps (1000 sequences x 1000 steps): the rules' invariants hold after every
// step, checked against times the test records itself.
TEST(AsStateMachine, InvariantsOverAMillionRandomSteps) {
  std::mt19937_64 rng(2026);
  std::bernoulli_distribution mostly(0.9), sometimes(0.2), rarely(0.02);
  std::uniform_real_distribution<double> dt(0.0, 1.5);
  long transitions = 0, drives = 0;
  for (int seq = 0; seq < 1000; ++seq) {
    AsStateMachine m;
    AsState prev = AsState::off;
    double t = 0.0, entered = 0.0;
    for (int k = 0; k < 1000; ++k) {
      t += dt(rng);
      AsInputs in;
      in.t_s = t;
      in.asms_on = mostly(rng);
      in.ebs_armed = mostly(rng);
      in.mission_selected = mostly(rng);
      in.go = sometimes(rng);
      in.emergency = rarely(rng);
      in.mission_finished = sometimes(rng);
      in.standstill = sometimes(rng);
      const AsOutputs o = m.step(in);
      ASSERT_EQ(o.status, AsStepStatus::ok);
      ASSERT_EQ(o.assi, assi_for(o.state));
      ASSERT_EQ(o.trigger_ebs, o.state == AsState::emergency);
      if (o.state != prev) {
        ++transitions;
        switch (o.state) {
          case AsState::ready: ASSERT_EQ(prev, AsState::off); break;
          case AsState::driving:
            ASSERT_EQ(prev, AsState::ready);
            ASSERT_TRUE(in.go);
            ASSERT_GE(t - entered, 5.0);
            ++drives;
            break;
          case AsState::finished:
            ASSERT_EQ(prev, AsState::driving);
            ASSERT_TRUE(in.mission_finished && in.standstill);
            break;
          case AsState::off:
            if (prev == AsState::emergency) {
              ASSERT_TRUE(!in.asms_on && in.standstill);
            }
            break;
          case AsState::emergency: ASSERT_NE(prev, AsState::off); break;
        }
        if (prev == AsState::emergency) {
          ASSERT_EQ(o.state, AsState::off) << "Emergency is latched";
        }
        entered = t;
      }
      if (o.may_move) {
        ASSERT_EQ(o.state, AsState::driving);
        ASSERT_GE(t - entered, 3.0);
      }
      prev = o.state;
    }
  }
  EXPECT_GT(transitions, 10000);  // the random inputs do exercise the machine
  EXPECT_GT(drives, 1000);
}

TEST(AsStateMachine, StepAllocatesNothing) {
  AsStateMachine m;
  fsd::testing::AllocationCounter count;
  for (int k = 0; k < 1000; ++k) (void)m.step(inputs(k * 0.1, static_cast<unsigned>(k) % kAllInputs));
  EXPECT_EQ(count.count(), 0u);
}

}  // namespace
