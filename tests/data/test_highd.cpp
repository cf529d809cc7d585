// highD reader: hand-made recording with two vehicles, one per driving direction.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "asvp/data/highd.hpp"

namespace {

const std::string kFixtures = std::string(ASVP_TEST_DATA_DIR) + "/fixtures/";
constexpr double kPi = 3.14159265358979323846;

TEST(Highd, CornerToCentreAndFlippedY) {
  const auto r = asvp::data::load_highd(kFixtures + "highd_01_tracks.csv");
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_DOUBLE_EQ(r->dt, 1.0 / 25.0);
  ASSERT_EQ(r->vehicles.size(), 2u);
  const auto& v1 = r->vehicles[0];
  EXPECT_EQ(v1.id, 1);
  EXPECT_EQ(v1.type, "car");
  EXPECT_DOUBLE_EQ(v1.length, 4.0);  // "width" is the extent along x
  EXPECT_DOUBLE_EQ(v1.width, 2.0);
  ASSERT_EQ(v1.states.size(), 3u);
  EXPECT_EQ(v1.states[0].step, 1);
  EXPECT_NEAR(v1.states[0].x, 102.0, 1e-12);   // 100 + 4 / 2
  EXPECT_NEAR(v1.states[0].y, -22.0, 1e-12);   // -(21 + 2 / 2)
  EXPECT_NEAR(v1.states[0].velocity, 30.0, 1e-12);
  EXPECT_NEAR(v1.states[0].orientation, 0.0, 1e-12);
  EXPECT_NEAR(*v1.states[0].acceleration, 1.0, 1e-12);
  // yVelocity -3 (image up) = +3 to the left in the right-handed frame.
  EXPECT_NEAR(v1.states[2].orientation, std::atan2(3.0, 30.0), 1e-12);
  EXPECT_NEAR(v1.states[2].velocity, std::hypot(30.0, 3.0), 1e-12);
  const auto& v2 = r->vehicles[1];
  EXPECT_EQ(v2.type, "truck");
  EXPECT_NEAR(std::fabs(v2.states[0].orientation), kPi, 1e-12);  // driving towards -x
  EXPECT_NEAR(*v2.states[0].acceleration, -0.5, 1e-12);         // +0.5 along x while driving -x
  EXPECT_NEAR(v2.states[0].x, 202.5, 1e-12);
  EXPECT_NEAR(v2.states[0].y, -10.0, 1e-12);
}

TEST(Highd, LanesFromMarkings) {
  const auto r = asvp::data::load_highd(kFixtures + "highd_01_tracks.csv");
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_FALSE(r->road.validate().has_value());
  ASSERT_EQ(r->road.lanes.size(), 4u);
  const auto& lanes = r->road.lanes;
  // Lower carriageway (+x), right to left: between markings 24-28, then 20-24.
  EXPECT_NEAR(lanes[0].centre[0].y, -26.0, 1e-12);
  EXPECT_NEAR(lanes[1].centre[0].y, -22.0, 1e-12);
  EXPECT_LT(lanes[0].centre[0].x, lanes[0].centre[1].x);
  EXPECT_EQ(lanes[0].left, 1);
  EXPECT_EQ(lanes[1].right, 0);
  EXPECT_EQ(lanes[1].left, -1);
  EXPECT_NEAR(lanes[0].width_at(0), 4.0, 1e-12);
  // Upper carriageway (-x), right to left: between 8-12, then 12-16.
  EXPECT_NEAR(lanes[2].centre[0].y, -10.0, 1e-12);
  EXPECT_NEAR(lanes[3].centre[0].y, -14.0, 1e-12);
  EXPECT_GT(lanes[2].centre[0].x, lanes[2].centre[1].x);
  EXPECT_EQ(lanes[2].left, 3);
  EXPECT_EQ(lanes[3].right, 2);
  EXPECT_EQ(lanes[1].left, -1);  // no link across the median
  // x range 102 .. 202.5 plus the 50 m margin.
  EXPECT_NEAR(lanes[0].centre[0].x, 102.0 - 50.0, 1e-12);
  EXPECT_NEAR(lanes[0].centre[1].x, 202.5 + 50.0, 1e-12);
}

TEST(Highd, Errors) {
  const std::string rec =
      "id,frameRate,upperLaneMarkings,lowerLaneMarkings\n1,25,8;12;16,20;24;28\n";
  const std::string meta = "id,drivingDirection\n1,2\n";
  const std::string tracks_head = "frame,id,x,y,width,height,xVelocity,yVelocity,xAcceleration,yAcceleration\n";
  auto r = asvp::data::parse_highd(tracks_head + "1,1,0,21,4,2,abc,0,0,0\n", rec, meta, "t");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("t:2"), std::string::npos) << r.error().message;
  EXPECT_NE(r.error().message.find("xVelocity"), std::string::npos) << r.error().message;
  r = asvp::data::parse_highd(tracks_head + "1,9,0,21,4,2,1,0,0,0\n", rec, meta, "t");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("tracksMeta"), std::string::npos) << r.error().message;
  r = asvp::data::parse_highd(tracks_head, "id,frameRate,upperLaneMarkings,lowerLaneMarkings\n1,25,8;x,20;24\n", meta, "t");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("upperLaneMarkings"), std::string::npos) << r.error().message;
  r = asvp::data::parse_highd(tracks_head, rec, "id,drivingDirection\n1,3\n", "t");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("drivingDirection"), std::string::npos) << r.error().message;
  EXPECT_FALSE(asvp::data::load_highd(kFixtures + "highd_01_recordingMeta.csv"));  // not a tracks file
}

}  // namespace
