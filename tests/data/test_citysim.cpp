// CitySim reader: hand-made freeway file (feet, mph, 30 fps, image axes).

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "asvp/data/citysim.hpp"

namespace {

const std::string kFixtures = std::string(ASVP_TEST_DATA_DIR) + "/fixtures/";
constexpr double kFt = 0.3048;
constexpr double kMph = 0.44704;

TEST(CitySim, ConvertsUnitsAxesAndShape) {
  const auto r = asvp::data::load_citysim(kFixtures + "citysim_freeway.csv");
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_DOUBLE_EQ(r->dt, 1.0 / 30.0);
  ASSERT_EQ(r->vehicles.size(), 2u);
  const auto& v1 = r->vehicles[0];
  EXPECT_EQ(v1.id, 1);
  ASSERT_EQ(v1.states.size(), 2u);
  EXPECT_EQ(v1.states[0].step, 10);
  EXPECT_NEAR(v1.states[0].x, 100.0 * kFt, 1e-9);
  EXPECT_NEAR(v1.states[0].y, -50.0 * kFt, 1e-9);
  EXPECT_NEAR(v1.states[0].velocity, 60.0 * kMph, 1e-9);
  EXPECT_NEAR(v1.states[0].orientation, 0.0, 1e-12);
  EXPECT_NEAR(v1.length, 15.0 * kFt, 1e-9);  // head to tail
  EXPECT_NEAR(v1.width, 6.0 * kFt, 1e-9);    // shorter bounding-box side
  // 1 mph more over one frame of 1/30 s (the track has only two frames).
  EXPECT_NEAR(*v1.states[0].acceleration, 1.0 * kMph * 30.0, 1e-9);
}

TEST(CitySim, HeadingFromTailToHead) {
  const std::string text =
      "frameNum,carId,carCenterXft,carCenterYft,headXft,headYft,tailXft,tailYft,speed,heading,course,laneId\n"
      "1,4,100,50,107,48,93,52,40,0,0,3\n";
  const auto r = asvp::data::parse_citysim(text, "c.csv");
  ASSERT_TRUE(r) << r.error().message;
  ASSERT_EQ(r->vehicles.size(), 1u);
  // Head 4 ft up the image (= to the left after flipping y) over 14 ft.
  EXPECT_NEAR(r->vehicles[0].states[0].orientation, std::atan2(4.0, 14.0), 1e-12);
  EXPECT_NEAR(r->vehicles[0].width, 1.8, 1e-12);  // no bounding box: the default
}

TEST(CitySim, LanesFromLaneIds) {
  const auto r = asvp::data::load_citysim(kFixtures + "citysim_freeway.csv");
  ASSERT_TRUE(r) << r.error().message;
  ASSERT_EQ(r->road.lanes.size(), 2u);
  EXPECT_FALSE(r->road.validate().has_value());
  // Lane 2 (image y 62 ft) is right of lane 1 (50 ft) after flipping y.
  EXPECT_EQ(r->road.lanes[0].id, 2);
  EXPECT_EQ(r->road.lanes[1].id, 1);
  EXPECT_NEAR(r->road.lanes[0].centre[0].y, -62.0 * kFt, 1e-9);
  EXPECT_NEAR(r->road.lanes[1].centre[0].y, -50.0 * kFt, 1e-9);
  // Width from the spacing of the two centres: 12 ft.
  EXPECT_NEAR(r->road.lanes[0].width_at(0), 12.0 * kFt, 1e-9);
  EXPECT_EQ(r->road.lanes[0].left, 1);
  EXPECT_EQ(r->road.lanes[1].right, 0);
}

TEST(CitySim, Errors) {
  const std::string head =
      "frameNum,carId,carCenterXft,carCenterYft,headXft,headYft,tailXft,tailYft,speed,heading,course,laneId\n";
  auto r = asvp::data::parse_citysim(head + "1,4,100,50,107,48,93,52,fast,0,0,3\n", "c.csv");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("c.csv:2"), std::string::npos) << r.error().message;
  EXPECT_NE(r.error().message.find("speed"), std::string::npos) << r.error().message;
  r = asvp::data::parse_citysim("frameNum,carId\n1,2\n", "c.csv");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("carCenterXft"), std::string::npos) << r.error().message;
  r = asvp::data::parse_citysim(head + "1,4,100,50,100,50,100,50,40,0,0,3\n", "c.csv");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("coincide"), std::string::npos) << r.error().message;
}

}  // namespace
