// SPDX-License-Identifier: Apache-2.0
// The motor guard: the stopping-distance law, and no free space whenever perception is
// missing, late, corrupt, out of order, mixed, faulty or shut down.
#include <gtest/gtest.h>

#include <cmath>

#include "scan_fixture.hpp"

extern "C" {
#include "motor_guard.h"
}

namespace {

using panonav_test::encode;
constexpr uint32_t kBase = PANONAV_CAN_DEFAULT_BASE_ID;

// 36 sectors of 10 degrees: `ahead` free metres forward, `behind` backward, 9 m elsewhere.
panonav_can_scan scan_with(float ahead, float behind, uint8_t seq, uint32_t ts,
                           uint8_t ahead_state = PANONAV_CAN_STATE_OBSTACLE) {
  panonav_can_scan s{};
  s.header = {seq, 0, 36, ts};
  for (int i = 0; i < 36; ++i) s.sectors[i] = {900, PANONAV_CAN_STATE_FREE};
  for (int i : {35, 0, 1}) s.sectors[i] = {panonav_can_range_cm(ahead), ahead_state};
  for (int i : {17, 18, 19})
    s.sectors[i] = {panonav_can_range_cm(behind), PANONAV_CAN_STATE_OBSTACLE};
  return s;
}

struct Guard : ::testing::Test {
  void SetUp() override {
    panonav_guard_default_config(&cfg);
    ASSERT_EQ(panonav_guard_init(&g, &cfg), 0);
    panonav_can_tx_init(&tx, kBase);
  }
  void status(uint32_t now, uint8_t health = 0) {
    panonav_can_status s{1, health, 10, 0};
    panonav_can_frame f;
    ASSERT_EQ(panonav_can_encode_status(&tx, &s, &f), 0);
    ASSERT_EQ(panonav_guard_on_frame(&g, &f, now), PANONAV_CAN_RX_STATUS);
  }
  int send(const panonav_can_scan& s, uint32_t now) {
    int rc = -100;
    for (const auto& f : encode(tx, s)) rc = panonav_guard_on_frame(&g, &f, now);
    return rc;
  }
  float v_at(float v, uint32_t now, float* omega = nullptr) {
    float vo = -1, wo = -1;
    panonav_guard_limit(&g, v, 0.3f, now, &vo, &wo);
    if (omega) *omega = wo;
    return vo;
  }
  panonav_guard_config cfg;
  panonav_guard g;
  panonav_can_tx tx;
};

// Independent check of the law: v t + v^2 / (2 a) = d - margin.
TEST_F(Guard, StoppingSpeedSatisfiesTheLaw) {
  for (float free_m : {0.36f, 0.5f, 1.0f, 2.0f, 5.0f, 100.0f}) {
    const float v = panonav_guard_stopping_speed(&cfg, free_m);
    const float travelled = v * cfg.reaction_s + v * v / (2 * cfg.decel_mps2);
    EXPECT_NEAR(travelled, free_m - cfg.margin_m, 1e-4f * free_m) << free_m;
  }
  EXPECT_EQ(panonav_guard_stopping_speed(&cfg, cfg.margin_m), 0.0f);
  EXPECT_EQ(panonav_guard_stopping_speed(&cfg, 0.1f), 0.0f);
  // No reaction time: the plain v = sqrt(2 a d).
  cfg.reaction_s = 0;
  EXPECT_NEAR(panonav_guard_stopping_speed(&cfg, 1.35f), 1.0f, 1e-5f);
}

TEST_F(Guard, NothingBeforeTheFirstScan) {
  status(0);
  float w;
  EXPECT_EQ(v_at(1.0f, 0, &w), 0.0f);
  EXPECT_EQ(w, 0.0f);
}

TEST_F(Guard, LimitsBySpaceInTheDirectionOfTravel) {
  status(0);
  ASSERT_EQ(send(scan_with(1.35f, 0.6f, 1, 1), 0), PANONAV_CAN_RX_SCAN);
  EXPECT_NEAR(panonav_guard_free_m(&g, 1.0f, 10), 1.35f, 1e-6f);
  EXPECT_NEAR(panonav_guard_free_m(&g, -1.0f, 10), 0.6f, 1e-6f);
  float w;
  const float fwd = v_at(5.0f, 10, &w);
  EXPECT_NEAR(fwd, panonav_guard_stopping_speed(&cfg, 1.35f), 1e-6f);
  EXPECT_EQ(w, 0.3f) << "turning passes while perception is trusted";
  EXPECT_EQ(v_at(0.1f, 10), 0.1f) << "slow enough already";
  EXPECT_NEAR(v_at(-5.0f, 10), -panonav_guard_stopping_speed(&cfg, 0.6f), 1e-6f);
}

TEST_F(Guard, UnknownAheadIsNotFree) {
  status(0);
  ASSERT_EQ(send(scan_with(5.0f, 5.0f, 1, 1, PANONAV_CAN_STATE_UNKNOWN), 0), PANONAV_CAN_RX_SCAN);
  EXPECT_EQ(v_at(1.0f, 0), 0.0f);
  EXPECT_GT(v_at(-1.0f, 0), -1.0f - 1e-6f);
  EXPECT_LT(v_at(-1.0f, 0), 0.0f) << "backwards is still known";
}

TEST_F(Guard, StaleScanStops) {
  status(0);
  ASSERT_EQ(send(scan_with(5, 5, 1, 1), 0), PANONAV_CAN_RX_SCAN);
  status(150);
  EXPECT_GT(v_at(1.0f, cfg.scan_timeout_ms), 0.0f);
  float w;
  EXPECT_EQ(v_at(1.0f, cfg.scan_timeout_ms + 1, &w), 0.0f);
  EXPECT_EQ(w, 0.0f);
}

TEST_F(Guard, MissingHeartbeatStops) {
  ASSERT_EQ(send(scan_with(5, 5, 1, 1), 0), PANONAV_CAN_RX_SCAN);
  EXPECT_EQ(v_at(1.0f, 0), 0.0f) << "no heartbeat yet";
  status(0);
  ASSERT_EQ(send(scan_with(5, 5, 2, 2), 100), PANONAV_CAN_RX_SCAN);
  ASSERT_EQ(send(scan_with(5, 5, 3, 3), 200), PANONAV_CAN_RX_SCAN);
  EXPECT_GT(v_at(1.0f, 200), 0.0f);
  ASSERT_EQ(send(scan_with(5, 5, 4, 4), 501), PANONAV_CAN_RX_SCAN);
  EXPECT_EQ(v_at(1.0f, 501), 0.0f);
}

TEST_F(Guard, FaultBitsStopButDegradedModelDoesNot) {
  ASSERT_EQ(send(scan_with(5, 5, 1, 1), 0), PANONAV_CAN_RX_SCAN);
  for (uint8_t bit : {PANONAV_CAN_HEALTH_CAMERA, PANONAV_CAN_HEALTH_INFERENCE,
                      PANONAV_CAN_HEALTH_LATENCY, PANONAV_CAN_HEALTH_BUS}) {
    status(0, bit);
    EXPECT_EQ(v_at(1.0f, 0), 0.0f) << int(bit);
  }
  status(0, PANONAV_CAN_HEALTH_DEGRADED_MODEL);
  EXPECT_GT(v_at(1.0f, 0), 0.0f);
}

TEST_F(Guard, CorruptFrameClearsFreeSpace) {
  status(0);
  ASSERT_EQ(send(scan_with(5, 5, 1, 1), 0), PANONAV_CAN_RX_SCAN);
  auto frames = encode(tx, scan_with(5, 5, 2, 2));
  frames[2].data[4] ^= 0x01;
  int rc = 0;
  for (const auto& f : frames) rc = panonav_guard_on_frame(&g, &f, 10);
  EXPECT_NE(rc, PANONAV_CAN_RX_SCAN);
  EXPECT_EQ(g.rx.counters.crc, 1u);
  EXPECT_EQ(v_at(1.0f, 10), 0.0f) << "the older good scan is not trusted after a corrupt one";
  ASSERT_EQ(send(scan_with(5, 5, 3, 3), 20), PANONAV_CAN_RX_SCAN);
  EXPECT_GT(v_at(1.0f, 20), 0.0f);
}

TEST_F(Guard, OutOfOrderScanClearsFreeSpace) {
  status(0);
  ASSERT_EQ(send(scan_with(5, 5, 5, 5), 0), PANONAV_CAN_RX_SCAN);
  EXPECT_EQ(send(scan_with(5, 5, 4, 6), 10), PANONAV_CAN_ERR_MIXED);
  EXPECT_EQ(g.rx.counters.sequence, 1u);
  EXPECT_EQ(v_at(1.0f, 10), 0.0f);
}

TEST_F(Guard, MixedScanClearsFreeSpace) {
  status(0);
  ASSERT_EQ(send(scan_with(5, 5, 1, 1), 0), PANONAV_CAN_RX_SCAN);
  const auto a = encode(tx, scan_with(5, 5, 2, 2));
  const auto b = encode(tx, scan_with(0.2f, 0.2f, 3, 3));
  std::vector<panonav_can_frame> mixed(a.begin(), a.begin() + 5);
  mixed.insert(mixed.end(), b.begin() + 5, b.end());
  for (const auto& f : mixed) panonav_guard_on_frame(&g, &f, 10);
  EXPECT_EQ(v_at(1.0f, 10), 0.0f);
}

TEST_F(Guard, MissingFrameNeverCompletesAndTimesOut) {
  status(0);
  ASSERT_EQ(send(scan_with(5, 5, 1, 1), 0), PANONAV_CAN_RX_SCAN);
  auto frames = encode(tx, scan_with(5, 5, 2, 2));
  frames.pop_back();
  for (const auto& f : frames) panonav_guard_on_frame(&g, &f, 100);
  status(190);
  EXPECT_GT(v_at(1.0f, 190), 0.0f) << "the last whole scan is still fresh";
  EXPECT_EQ(v_at(1.0f, 201), 0.0f);
}

TEST_F(Guard, StopScanOnShutdown) {
  status(0);
  ASSERT_EQ(send(scan_with(5, 5, 1, 1), 0), PANONAV_CAN_RX_SCAN);
  auto stop = scan_with(5, 5, 2, 2);
  stop.header.flags = PANONAV_CAN_SCAN_FLAG_STOP;
  ASSERT_EQ(send(stop, 10), PANONAV_CAN_RX_SCAN);
  EXPECT_EQ(v_at(1.0f, 10), 0.0f);
}

TEST_F(Guard, RejectsUnusableConfig) {
  panonav_guard_config bad = cfg;
  bad.decel_mps2 = 0;
  EXPECT_EQ(panonav_guard_init(&g, &bad), PANONAV_CAN_ERR_ARG);
  bad = cfg;
  bad.scan_timeout_ms = 0;
  EXPECT_EQ(panonav_guard_init(&g, &bad), PANONAV_CAN_ERR_ARG);
  bad = cfg;
  bad.margin_m = std::nanf("");
  EXPECT_EQ(panonav_guard_init(&g, &bad), PANONAV_CAN_ERR_ARG);
}

TEST_F(Guard, NanCommandStops) {
  status(0);
  ASSERT_EQ(send(scan_with(5, 5, 1, 1), 0), PANONAV_CAN_RX_SCAN);
  EXPECT_EQ(v_at(std::nanf(""), 0), 0.0f);
}

}  // namespace
