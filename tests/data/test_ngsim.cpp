// NGSIM reader: hand-made raw and DataHub files with hand-computed conversions.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "asvp/data/ngsim.hpp"

namespace {

const std::string kFixtures = std::string(ASVP_TEST_DATA_DIR) + "/fixtures/";
constexpr double kFt = 0.3048;

const asvp::data::RecordedVehicle* find(const asvp::data::RecordedScene& s, int id) {
  for (const auto& v : s.vehicles)
    if (v.id == id) return &v;
  return nullptr;
}

TEST(Ngsim, RawFileConvertsUnitsAndFrontToCentre) {
  const auto r = asvp::data::load_ngsim(kFixtures + "ngsim_raw.txt");
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_DOUBLE_EQ(r->dt, 0.1);
  const auto* v1 = find(*r, 1);
  ASSERT_NE(v1, nullptr);
  ASSERT_EQ(v1->states.size(), 3u);
  EXPECT_EQ(v1->states[0].step, 100);
  // Local_Y 100 ft is the front centre of a 15 ft vehicle: centre at 92.5 ft.
  EXPECT_NEAR(v1->states[0].x, 92.5 * kFt, 1e-9);
  EXPECT_NEAR(v1->states[0].y, -6.0 * kFt, 1e-9);  // Local_X grows to the right
  EXPECT_NEAR(v1->states[0].velocity, 50.0 * kFt, 1e-9);
  ASSERT_TRUE(v1->states[0].acceleration.has_value());
  EXPECT_NEAR(*v1->states[0].acceleration, 1.0 * kFt, 1e-9);
  EXPECT_NEAR(v1->states[0].orientation, 0.0, 1e-12);
  EXPECT_NEAR(v1->length, 15.0 * kFt, 1e-9);
  EXPECT_NEAR(v1->width, 6.0 * kFt, 1e-9);
  EXPECT_EQ(v1->type, "car");
  const auto* v2 = find(*r, 2);
  ASSERT_NE(v2, nullptr);
  EXPECT_EQ(v2->type, "truck");
  EXPECT_NEAR(v2->states[0].x, 140.0 * kFt, 1e-9);
}

TEST(Ngsim, ReusedVehicleIdIsSplitIntoTracks) {
  const auto r = asvp::data::load_ngsim(kFixtures + "ngsim_raw.txt");
  ASSERT_TRUE(r) << r.error().message;
  ASSERT_EQ(r->vehicles.size(), 4u);  // 1, 1 again (frames 200-201), 2, 3
  const auto* again = find(*r, 100001);
  ASSERT_NE(again, nullptr);
  ASSERT_EQ(again->states.size(), 2u);
  EXPECT_EQ(again->states[0].step, 200);
  EXPECT_NEAR(again->states[1].x, (305.0 - 7.5) * kFt, 1e-9);
  EXPECT_EQ(find(*r, 1)->states.back().step, 102);
}

TEST(Ngsim, HeadingFromTheMotion) {
  const auto r = asvp::data::load_ngsim(kFixtures + "ngsim_raw.txt");
  ASSERT_TRUE(r) << r.error().message;
  const auto* v3 = find(*r, 3);
  ASSERT_NE(v3, nullptr);
  // 10 ft forward and 1 ft to the right per frame.
  for (const auto& s : v3->states) EXPECT_NEAR(s.orientation, std::atan2(-1.0, 10.0), 1e-9);
}

TEST(Ngsim, LanesFromLaneIds) {
  const auto r = asvp::data::load_ngsim(kFixtures + "ngsim_raw.txt");
  ASSERT_TRUE(r) << r.error().message;
  ASSERT_EQ(r->road.lanes.size(), 2u);
  EXPECT_FALSE(r->road.validate().has_value());
  // Right to left: Lane_ID 2 (18 ft from the left edge), then Lane_ID 1 (6 ft, the median).
  const auto& right = r->road.lanes[0];
  const auto& left = r->road.lanes[1];
  EXPECT_EQ(right.id, 2);
  EXPECT_EQ(left.id, 1);
  EXPECT_NEAR(right.centre.front().y, -18.0 * kFt, 1e-9);
  EXPECT_NEAR(left.centre.front().y, -6.0 * kFt, 1e-9);
  EXPECT_NEAR(right.width_at(0), 12.0 * kFt, 1e-9);
  EXPECT_EQ(right.left, 1);
  EXPECT_EQ(left.right, 0);
  EXPECT_EQ(right.right, -1);
  // x from the smallest recorded centre - 50 m to the largest + 50 m.
  EXPECT_NEAR(right.centre.front().x, 92.5 * kFt - 50.0, 1e-9);
  EXPECT_NEAR(right.centre.back().x, 297.5 * kFt + 50.0, 1e-9);
}

TEST(Ngsim, DataHubNeedsALocationWhenMixed) {
  const auto mixed = asvp::data::load_ngsim(kFixtures + "ngsim_datahub.csv");
  ASSERT_FALSE(mixed);
  EXPECT_NE(mixed.error().message.find("several locations"), std::string::npos) << mixed.error().message;
  asvp::data::NgsimOptions o;
  o.location = "US-101";
  const auto r = asvp::data::load_ngsim(kFixtures + "ngsim_datahub.csv", o);
  ASSERT_TRUE(r) << r.error().message;
  ASSERT_EQ(r->vehicles.size(), 1u);
  const auto& v = r->vehicles[0];
  EXPECT_EQ(v.id, 5);
  ASSERT_EQ(v.states.size(), 2u);  // rows out of order in the file
  EXPECT_EQ(v.states[0].step, 10);
  EXPECT_NEAR(v.states[0].x, (196.0 - 8.0) * kFt, 1e-9);
  EXPECT_NEAR(*v.states[0].acceleration, -2.0 * kFt, 1e-9);
}

TEST(Ngsim, ErrorsNameLineAndColumn) {
  const std::string text =
      "1 100 3 0 6.0 100.0 0 0 15.0 6.0 2 50.0 1.0 1 0 0 0 0\n"
      "1 101 3 0 6.0 105.0 0 0 15.0 6.0 2 fast 1.0 1 0 0 0 0\n";
  const auto r = asvp::data::parse_ngsim(text, "t.txt");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("t.txt:2"), std::string::npos) << r.error().message;
  EXPECT_NE(r.error().message.find("v_Vel"), std::string::npos) << r.error().message;
  const auto short_row = asvp::data::parse_ngsim("1 100 3\n", "s.txt");
  ASSERT_FALSE(short_row);
  EXPECT_NE(short_row.error().message.find("s.txt:1"), std::string::npos);
  const auto missing = asvp::data::parse_ngsim("Vehicle_ID,Frame_ID\n1,2\n", "h.csv");
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("Local_X"), std::string::npos) << missing.error().message;
  EXPECT_FALSE(asvp::data::load_ngsim(kFixtures + "no_such_file.txt"));
}

}  // namespace
