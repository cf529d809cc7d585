// I-80 car-following pairs: CSV parsing, gzip reading through zlib, conversion to a scene.

#include <gtest/gtest.h>
#include <zlib.h>

#include <cstdio>
#include <filesystem>
#include <set>
#include <string>

#include "asvp/data/i80_pairs.hpp"

namespace {

const std::string kHeader =
    "pair_id,time,duration,vehicle_id,frame_id,local_x,local_y,v_length,v_width,v_class,v_vel,v_acc,lane_id,"
    "preceding,space_headway,time_headway,preceding_local_y,preceding_length,preceding_width,preceding_class,"
    "preceding_vel,preceding_acc\n";

std::string two_pairs() {
  return kHeader +
         "55-44,0,0.2,55,513,5.33,134.55,4.69,1.65,2,6.82,0.04,2,44,8.59,1.19,143.14,4.05,1.92,2,8.71,-0.76\n"
         "55-44,0.1,0.2,55,514,5.33,135.24,4.69,1.65,2,6.82,0.02,2,44,8.76,1.22,144.00,4.05,1.92,2,8.63,-0.71\n"
         "55-44,0.2,0.2,55,515,5.33,135.92,4.69,1.65,2,6.82,0.02,2,44,8.92,1.24,144.84,4.05,1.92,2,8.56,-0.67\n"
         "60-57,0,0.1,60,600,1.00,50.00,15.00,2.50,3,10.00,0.50,1,57,20.00,2.00,70.00,5.00,2.00,2,11.00,0.00\n"
         "60-57,0.1,0.1,60,601,1.00,51.00,15.00,2.50,3,10.05,0.50,1,57,20.05,2.00,71.10,5.00,2.00,2,11.00,0.00\n";
}

TEST(I80Pairs, ParsesPairs) {
  const auto r = asvp::data::parse_i80_pairs(two_pairs(), "p.csv");
  ASSERT_TRUE(r) << r.error().message;
  ASSERT_EQ(r->size(), 2u);
  const auto& p = (*r)[0];
  EXPECT_EQ(p.pair_id, "55-44");
  EXPECT_EQ(p.follower_id, 55);
  EXPECT_EQ(p.leader_id, 44);
  EXPECT_DOUBLE_EQ(p.follower_length, 4.69);
  EXPECT_DOUBLE_EQ(p.leader_width, 1.92);
  ASSERT_EQ(p.samples.size(), 3u);
  EXPECT_EQ(p.samples[1].frame, 514);
  EXPECT_DOUBLE_EQ(p.samples[1].follower_y, 135.24);
  EXPECT_DOUBLE_EQ(p.samples[2].leader_accel, -0.67);
  EXPECT_EQ((*r)[1].follower_class, 3);
}

TEST(I80Pairs, SceneIsALongitudinalReplay) {
  const auto r = asvp::data::parse_i80_pairs(two_pairs(), "p.csv");
  ASSERT_TRUE(r) << r.error().message;
  const auto scene = asvp::data::pair_scene((*r)[1], 3.7);
  EXPECT_DOUBLE_EQ(scene.dt, 0.1);
  ASSERT_EQ(scene.road.lanes.size(), 1u);
  EXPECT_FALSE(scene.road.validate().has_value());
  ASSERT_EQ(scene.vehicles.size(), 2u);
  const auto& f = scene.vehicles[0];
  const auto& l = scene.vehicles[1];
  EXPECT_EQ(f.id, 60);
  EXPECT_EQ(l.id, 57);
  EXPECT_EQ(f.type, "truck");
  // Centres: front bumper minus half the length; on the lane centre line y = 0.
  EXPECT_DOUBLE_EQ(f.states[0].x, 50.0 - 7.5);
  EXPECT_DOUBLE_EQ(l.states[1].x, 71.10 - 2.5);
  EXPECT_DOUBLE_EQ(f.states[0].y, 0.0);
  EXPECT_EQ(f.states[1].step, 601);
  EXPECT_DOUBLE_EQ(f.states[1].velocity, 10.05);
  EXPECT_DOUBLE_EQ(*l.states[0].acceleration, 0.0);
  // The lane covers both vehicles.
  EXPECT_LT(scene.road.lanes[0].centre.front().x, 42.5);
  EXPECT_GT(scene.road.lanes[0].centre.back().x, 68.6);
}

TEST(I80Pairs, ReadsGzipThroughZlib) {
  const auto path = (std::filesystem::temp_directory_path() / "asvp_test_i80_pairs.csv.gz").string();
  const std::string text = two_pairs();
  gzFile g = gzopen(path.c_str(), "wb");
  ASSERT_NE(g, nullptr);
  ASSERT_EQ(gzwrite(g, text.data(), static_cast<unsigned>(text.size())), static_cast<int>(text.size()));
  gzclose(g);
  const auto r = asvp::data::load_i80_pairs(path);
  std::filesystem::remove(path);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->size(), 2u);
}

TEST(I80Pairs, FrameGapStartsASegment) {
  const auto r = asvp::data::parse_i80_pairs(kHeader + "55-44,0,1,55,513,5,1,4,1,2,6,0,2,44,8,1,143,4,1,2,8,0\n"
                                                       "55-44,0.1,1,55,514,5,2,4,1,2,6,0,2,44,8,1,144,4,1,2,8,0\n"
                                                       "55-44,0.2,1,55,600,5,9,4,1,2,6,0,2,44,8,1,150,4,1,2,8,0\n",
                                             "p.csv");
  ASSERT_TRUE(r) << r.error().message;
  ASSERT_EQ(r->size(), 2u);
  EXPECT_EQ((*r)[0].pair_id, "55-44");
  EXPECT_EQ((*r)[0].samples.size(), 2u);
  EXPECT_EQ((*r)[1].pair_id, "55-44#2");
  EXPECT_EQ((*r)[1].base_id, "55-44");
  EXPECT_EQ((*r)[1].segment, 2);
  ASSERT_EQ((*r)[1].samples.size(), 1u);
  EXPECT_EQ((*r)[1].samples[0].frame, 600);
}

TEST(I80Pairs, ErrorsNameLineAndColumn) {
  auto r = asvp::data::parse_i80_pairs(kHeader + "55-44,0,1,55,513,5,1x,4,1,2,6,0,2,44,8,1,143,4,1,2,8,0\n", "p.csv");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("p.csv:2"), std::string::npos) << r.error().message;
  EXPECT_NE(r.error().message.find("local_y"), std::string::npos) << r.error().message;
  r = asvp::data::parse_i80_pairs(kHeader + "55-44,0,1,55,515,5,1,4,1,2,6,0,2,44,8,1,143,4,1,2,8,0\n"
                                            "55-44,0,1,55,514,5,1,4,1,2,6,0,2,44,8,1,143,4,1,2,8,0\n",
                                  "p.csv");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("p.csv:3: column frame_id"), std::string::npos) << r.error().message;
  r = asvp::data::parse_i80_pairs("pair_id,time\n1,2\n", "p.csv");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("missing column duration"), std::string::npos) << r.error().message;
  EXPECT_FALSE(asvp::data::load_i80_pairs("/nonexistent/pairs.csv.gz"));
}

TEST(I80Pairs, ShippedFile) {
  const std::string path = std::string(ASVP_SHARED_DATA_DIR) + "/ngsim-i80-car-following/i80_car_following.csv.gz";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "shared data not found: " << path;
  const auto r = asvp::data::load_i80_pairs(path);
  ASSERT_TRUE(r) << r.error().message;
  std::set<std::string> pairs;
  std::size_t rows = 0;
  for (const auto& p : *r) {
    pairs.insert(p.base_id);
    rows += p.samples.size();
    EXPECT_GE(p.follower_length, 1.0) << p.pair_id;
  }
  // 107 distinct pair_id values (counted with awk over the file; the data README says 106).
  EXPECT_EQ(pairs.size(), 107u);
  EXPECT_EQ(rows, 51512u);        // every data line of the file (51513 lines with the header)
}

}  // namespace
