// The data behind `asvp view`: reading the three sources, what the page is fed (decoded here
// independently of the viewer), the derived series, determinism, the figures.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "asvp/data/result_json.hpp"
#include "asvp/data/snapshot.hpp"
#include "asvp/eval/closed_loop.hpp"
#include "asvp/eval/report.hpp"
#include "asvp/planner.hpp"

namespace asvp::eval::report {
namespace {

using Json = nlohmann::json;

// ------------------------------------------------------------------ helpers (independent decoder)

std::vector<long long> ints(const std::string& packed, bool delta) {
  std::vector<long long> out;
  if (packed.empty()) return out;
  std::stringstream ss(packed);
  std::string cell;
  long long acc = 0;
  while (std::getline(ss, cell, ',')) {
    long long v = std::stoll(cell);
    if (delta) {
      acc += v;
      v = acc;
    }
    out.push_back(v);
  }
  return out;
}

std::size_t count_of(const std::string& text, const std::string& needle) {
  std::size_t n = 0;
  for (std::size_t at = text.find(needle); at != std::string::npos; at = text.find(needle, at + needle.size())) ++n;
  return n;
}

// A four-line episode, written by hand: 3 vehicles on a 3-lane road (width 4 m), 3 steps,
// 2 cycles, a collision.
//  vehicle 0 = ego in lane 1 (y = 4) at x = 100; 7 ahead in lane 1; 9 in lane 2 (left of the
//  ego lane), 20 m behind; 5 in lane 1, 150 m ahead (beyond the agent range of 100 m).
const char* kMiniLog =
    R"({"type":"header","format":"asvp-closed-loop-episode-1","seed":3,"method":"asvp","tracking":"feedforward","sim_hz":5.000000,"plan_hz":5.000000,"duration":0.4,"lanes":3,"lane_width":4.000000,"speed_limit":20.000000,"see_behind":true,"step_fields":["id","x","y","heading","speed"],"trajectory_fields":["t","x","y","speed","s","d"],"vehicles":[{"id":0,"length":4.880,"width":1.900},{"id":7,"length":5.000,"width":2.000},{"id":9,"length":5.000,"width":2.000},{"id":5,"length":5.000,"width":2.000}]}
{"type":"step","step":0,"t":0.000,"v":[[0,100.000,4.000,0.0000,15.000],[7,130.000,4.000,0.0000,12.000],[9,80.000,8.000,0.0000,18.000],[5,250.000,4.000,0.0000,10.000]]}
{"type":"cycle","step":0,"t":0.000,"status":"success","fallback":false,"behavior":"keep","ego_lane":1,"target_lane":1,"ref":{"x0":-900.000,"y0":4.000,"heading":0.000000},"trajectory":[[0.000,100.000,4.000,15.000,1000.000,0.000],[0.200,103.000,4.000,15.000,1003.000,0.000],[0.400,106.000,4.000,15.000,1006.000,0.000]],"corridor":[{"lane":"C","layer":0,"lt":0.000,"ut":0.400,"s":[1000.000,1006.000],"d":[-0.500,0.500]},{"lane":"C","layer":1,"lt":0.400,"ut":0.900,"s":[1002.000,1015.000],"d":[-1.050,1.050]}],"voxels":[{"lane":"C","layer":0,"lt":0.000,"ut":0.400,"s":[1000.000,1006.000],"d":[-0.500,0.500]},{"lane":"C","layer":1,"lt":0.400,"ut":0.900,"s":[1002.000,1015.000],"d":[-1.050,1.050]}]}
{"type":"step","step":1,"t":0.200,"v":[[0,103.000,4.000,0.0000,15.000],[7,132.400,4.000,0.0000,12.000],[9,83.600,8.000,0.0000,18.000],[5,252.000,4.000,0.0000,10.000]]}
{"type":"cycle","step":1,"t":0.200,"status":"all_candidates_failed","fallback":true,"behavior":"keep","ego_lane":1,"target_lane":1,"ref":{"x0":-900.000,"y0":4.000,"heading":0.000000},"trajectory":[],"corridor":[],"voxels":[]}
{"type":"step","step":2,"t":0.400,"v":[[0,106.000,4.000,0.0000,15.000],[7,134.800,4.000,0.0000,12.000],[5,254.000,4.000,0.0000,10.000]]}
{"type":"collision","step":2,"t":0.400,"a":0,"b":7}
{"type":"end","step":2,"t":0.400,"ego_collisions":1}
)";

LoadOptions no_csv() {
  LoadOptions o;
  o.auto_cycles_csv = false;
  return o;
}

// ------------------------------------------------------------------ the hand-written log

TEST(ReportLoad, MiniLogCounts) {
  const Episode e = parse_episode(kMiniLog, "mini.jsonl", no_csv());
  EXPECT_EQ(e.kind, "closed_loop");
  EXPECT_EQ(e.road.kind, "straight");
  EXPECT_EQ(e.road.lanes, 3);
  ASSERT_EQ(e.vehicles.size(), 4u);
  EXPECT_EQ(e.vehicles[0].role, "ego");
  EXPECT_EQ(e.vehicles[1].id, 7);
  EXPECT_DOUBLE_EQ(e.vehicles[0].length, 4.88);
  ASSERT_EQ(e.frames.size(), 3u);
  EXPECT_EQ(e.frames[0].poses.size(), 4u);
  EXPECT_EQ(e.frames[2].poses.size(), 3u);  // vehicle 9 left
  ASSERT_EQ(e.cycles.size(), 2u);
  EXPECT_EQ(e.cycles[0].frame, 0);
  EXPECT_EQ(e.cycles[1].frame, 1);
  EXPECT_TRUE(e.cycles[0].has_detail);
  EXPECT_FALSE(e.cycles[1].has_detail);
  EXPECT_EQ(e.cycles[1].status, "all_candidates_failed");
  EXPECT_TRUE(e.cycles[1].fallback);
  EXPECT_EQ(e.cycles[0].sequence.size(), 2u);
  EXPECT_EQ(e.cycles[0].corridor.size(), 2u);
  EXPECT_FALSE(e.cycles[0].has_all_voxels);
  EXPECT_TRUE(e.cycles[0].candidates.empty());
  ASSERT_EQ(e.collisions.size(), 1u);
  EXPECT_EQ(e.collisions[0].b, 7);
  // The limits of the log's method with the road's speed limit.
  EXPECT_DOUBLE_EQ(e.limits.v_max, 20.0);
  EXPECT_DOUBLE_EQ(e.limits.j_d_max, PlannerParams{}.j_d_max);
}

TEST(ReportLoad, MiniLogFrenetAgentsAndLanes) {
  const Episode e = parse_episode(kMiniLog, "mini.jsonl", no_csv());
  const CycleView& c = e.cycles[0];
  EXPECT_DOUBLE_EQ(c.ego_s, 1000.0);  // x - x0 = 100 + 900
  EXPECT_DOUBLE_EQ(c.ego_d, 0.0);
  // Ego lane 1 of 3: all three neighbours exist; bands of 4 m around 0, +-4.
  for (int k = 0; k < 3; ++k) {
    EXPECT_TRUE(c.lanes[static_cast<std::size_t>(k)].exists) << k;
    EXPECT_EQ(c.lanes[static_cast<std::size_t>(k)].lane_index, k);
    EXPECT_DOUBLE_EQ(c.lanes[static_cast<std::size_t>(k)].centre, (k - 1) * 4.0);
  }
  // Vehicle 5 is 150 m ahead: beyond the agent range. 7 in C ahead, 9 in L behind.
  ASSERT_EQ(c.agents.size(), 2u);
  const AgentView& a7 = c.agents[0];
  EXPECT_EQ(a7.id, 7);
  EXPECT_DOUBLE_EQ(a7.s, 1030.0);
  EXPECT_DOUBLE_EQ(a7.speed, 12.0);
  EXPECT_FALSE(a7.in_lane[0]);
  EXPECT_TRUE(a7.in_lane[1]);
  EXPECT_FALSE(a7.in_lane[2]);
  EXPECT_FALSE(a7.ignored_in_current);
  const AgentView& a9 = c.agents[1];
  EXPECT_EQ(a9.id, 9);
  EXPECT_DOUBLE_EQ(a9.d, 4.0);
  EXPECT_TRUE(a9.in_lane[2]);
  EXPECT_FALSE(a9.in_lane[1]);
  EXPECT_TRUE(c.agents_reconstructed);
}

TEST(ReportLoad, MiniLogDerivativesByFiniteDifferences) {
  const Episode e = parse_episode(kMiniLog, "mini.jsonl", no_csv());
  const CycleView& c = e.cycles[0];
  EXPECT_FALSE(c.exact_derivatives);
  ASSERT_EQ(c.trajectory.size(), 3u);
  for (const Sample& s : c.trajectory) {
    EXPECT_NEAR(s.s_dot, 15.0, 1e-12);
    EXPECT_NEAR(s.d_dot, 0.0, 1e-12);
    EXPECT_NEAR(s.s_ddot, 0.0, 1e-9);
  }
}

TEST(ReportLoad, RejectsWhatItCannotRead) {
  EXPECT_THROW((void)parse_episode("", "empty.json"), std::runtime_error);
  EXPECT_THROW((void)parse_episode("{\"hello\": 1}", "other.json"), std::runtime_error);
  EXPECT_THROW((void)parse_episode("not json", "x.txt"), std::runtime_error);
  try {
    (void)parse_episode("{\"type\":\"header\",\"format\":\"something-else\"}\n", "odd.jsonl");
    FAIL() << "no exception";
  } catch (const std::runtime_error& ex) {
    EXPECT_NE(std::string(ex.what()).find("odd.jsonl"), std::string::npos);
    EXPECT_NE(std::string(ex.what()).find("something-else"), std::string::npos);
  }
  EXPECT_THROW((void)load_episode("/nonexistent/episode.jsonl"), std::runtime_error);
}

TEST(ReportData, MiniLogExportDecodes) {
  const Episode e = parse_episode(kMiniLog, "mini.jsonl", no_csv());
  const Json j = Json::parse(report_data_json(e));
  EXPECT_EQ(j["format"], "asvp-report-1");
  EXPECT_EQ(j["frames"]["n"], 3);
  // Tracks: one per vehicle, each as long as the frames it appears in: 3 + 3 + 2 + 3 poses.
  std::size_t poses = 0;
  for (const Json& t : j["frames"]["tracks"]) {
    const auto x = ints(t[2].get<std::string>(), true);
    EXPECT_EQ(x.size(), ints(t[5].get<std::string>(), true).size());
    poses += x.size();
  }
  EXPECT_EQ(j["frames"]["tracks"].size(), 4u);
  EXPECT_EQ(poses, 11u);
  // Vehicle 7 at 130, 132.4, 134.8 m, in cm.
  const Json& t7 = j["frames"]["tracks"][1];
  EXPECT_EQ(t7[0], 1);
  EXPECT_EQ(ints(t7[2].get<std::string>(), true), (std::vector<long long>{13000, 13240, 13480}));
  EXPECT_EQ(j["cycles"]["n"], 2);
  EXPECT_EQ(ints(j["cycles"]["detail"].get<std::string>(), false), (std::vector<long long>{1, 0}));
  ASSERT_EQ(j["details"].size(), 1u);
  const Json& d = j["details"][0];
  EXPECT_EQ(d["c"], 0);
  EXPECT_EQ(ints(d["seq"].get<std::string>(), false).size(), 2u * 11u);
  const auto cor = ints(d["cor"].get<std::string>(), false);
  ASSERT_EQ(cor.size(), 2u * 11u);
  // Second corridor box: C, layer 1, 0.4-0.9 s, s 2-15 m from s0, d +-1.05 m.
  EXPECT_EQ(std::vector<long long>(cor.begin() + 11, cor.begin() + 19),
            (std::vector<long long>{1, 1, 400, 900, 2000, 15000, -1050, 1050}));
  EXPECT_TRUE(d["vox"].is_null());
  EXPECT_TRUE(d["cand"].is_null());
  const auto agents = ints(d["agents"].get<std::string>(), false);
  ASSERT_EQ(agents.size(), 2u * 7u);
  EXPECT_EQ(agents[0], 7);
  EXPECT_EQ(agents[1], 30000);  // 30 m ahead
  EXPECT_EQ(agents[6], 2);      // lane C
  EXPECT_EQ(agents[7 + 6], 4);  // lane L
  const auto traj_s = ints(d["traj"][1].get<std::string>(), true);
  EXPECT_EQ(traj_s, (std::vector<long long>{0, 3000, 6000}));
  EXPECT_EQ(j["collisions"].size(), 1u);
  EXPECT_EQ(j["selected"], 0);
}

TEST(ReportData, DetailEveryKeepsTheSelectedCycle) {
  const Episode e = parse_episode(kMiniLog, "mini.jsonl", no_csv());
  ReportOptions o;
  o.detail_every = 5;
  const Json j = Json::parse(report_data_json(e, o));
  EXPECT_EQ(j["detail_every"], 5);
  EXPECT_EQ(j["details"].size(), 1u);  // cycle 0: kept (0 % 5 == 0 and selected)
}

// The mini log's first cycle with what the runner logs since the candidates were added: every
// candidate, the scene's agents (rows of agent_fields) and every voxel (rows of voxel_fields).
std::string mini_log_with_scene() {
  std::string log = kMiniLog;
  const std::string fields = "\"trajectory_fields\":[\"t\",\"x\",\"y\",\"speed\",\"s\",\"d\"]";
  log.replace(log.find(fields), fields.size(),
              fields + R"(,"voxel_fields":["index","lane","s_lo","s_hi","d_lo","d_hi","front_agent","rear_agent"],)"
                       R"("agent_fields":["id","s","d","speed","length","width","lanes"],"log_voxels":"all")");
  // Cycle 0: keep succeeded (sequence C0, C1), left failed in the QP, right reported no lane
  // (made up: the loader takes what the log says). Agent 11 is not in the poses at all.
  const std::string end_of_cycle0 = R"("d":[-1.050,1.050]}]})" "\n" R"({"type":"step","step":1)";
  const std::size_t at = log.find(end_of_cycle0);
  const std::string scene =
      R"(,"candidates":[)"
      R"({"behavior":"keep","failure":"none","reason":"","cost":12.500,"selection_cost":13.250,"layers_used":2,"tail_removals":0,"qps_solved":2,"sequence":{"voxels":[0,1],"switch_layer":-1}},)"
      R"({"behavior":"left","failure":"qp_failed","reason":"d QP infeasible","cost":20.000,"selection_cost":null,"layers_used":2,"tail_removals":1,"qps_solved":4,"sequence":{"voxels":[0,2],"switch_layer":0}},)"
      R"({"behavior":"right","failure":"no_lane","reason":"no right lane","cost":0.000,"selection_cost":0.000,"layers_used":0,"tail_removals":0,"qps_solved":0,"sequence":null}],)"
      R"("agents":[[7,1030.000,0.000,12.000,5.000,2.000,2],[9,980.000,4.000,18.000,5.000,2.000,4],[11,995.000,0.100,14.000,4.500,1.800,3]],)"
      R"("layers":[{"layer":0,"lt":0.000,"ut":0.400,"voxels":[[0,"C",1000.000,1006.000,-0.500,0.500,7,-1]]},)"
      R"({"layer":1,"lt":0.400,"ut":0.900,"voxels":[[0,"R",990.000,1040.000,-6.000,-2.000,-1,-1],[1,"C",1002.000,1015.000,-1.050,1.050,7,11],[2,"L",985.500,1030.250,2.000,6.000,-1,9]]}])";
  log.insert(at + std::string(R"("d":[-1.050,1.050]}])").size(), scene);
  return log;
}

TEST(ReportLoad, MiniLogWithCandidatesAgentsAndAllVoxels) {
  const Episode e = parse_episode(mini_log_with_scene(), "mini.jsonl", no_csv());
  const CycleView& c = e.cycles[0];
  ASSERT_TRUE(c.has_all_voxels);
  ASSERT_EQ(c.voxels.size(), 4u);
  const Box& l = c.voxels[3];
  EXPECT_EQ(l.lane, 'L');
  EXPECT_EQ(l.layer, 1);
  EXPECT_EQ(l.index, 2);
  EXPECT_DOUBLE_EQ(l.lt, 0.4);
  EXPECT_DOUBLE_EQ(l.ut, 0.9);
  EXPECT_DOUBLE_EQ(l.s_lo, 985.5);
  EXPECT_DOUBLE_EQ(l.s_hi, 1030.25);
  EXPECT_DOUBLE_EQ(l.d_lo, 2.0);
  EXPECT_EQ(l.front_agent, -1);
  EXPECT_EQ(l.rear_agent, 9);
  EXPECT_EQ(c.voxels[2].front_agent, 7);
  ASSERT_EQ(c.candidates.size(), 3u);
  EXPECT_EQ(c.candidates[1].behavior, "left");
  EXPECT_EQ(c.candidates[1].failure, "qp_failed");
  EXPECT_EQ(c.candidates[1].reason, "d QP infeasible");
  EXPECT_DOUBLE_EQ(c.candidates[1].cost, 20.0);
  EXPECT_EQ(c.candidates[1].tail_removals, 1);
  EXPECT_EQ(c.candidates[1].qps_solved, 4);
  EXPECT_EQ(c.candidates[1].sequence, (std::vector<int>{0, 2}));
  EXPECT_EQ(c.candidates[1].switch_layer, 0);
  EXPECT_DOUBLE_EQ(c.candidates[0].selection_cost, 13.25);
  EXPECT_TRUE(c.candidates[2].sequence.empty());
  // The planner's agents, not the reconstruction (which would find 7 and 9 only, 9 at s = 980
  // too but never 11, which is not in the poses).
  EXPECT_FALSE(c.agents_reconstructed);
  ASSERT_EQ(c.agents.size(), 3u);
  EXPECT_EQ(c.agents[2].id, 11);
  EXPECT_DOUBLE_EQ(c.agents[2].length, 4.5);
  EXPECT_TRUE(c.agents[2].in_lane[0]);
  EXPECT_TRUE(c.agents[2].in_lane[1]);
  EXPECT_FALSE(c.agents[2].in_lane[2]);
  EXPECT_TRUE(c.agents[2].ignored_in_current);  // in C, behind the ego (s0 = 1000)
  EXPECT_FALSE(c.agents[0].ignored_in_current);
  EXPECT_FALSE(c.agents[1].ignored_in_current);  // behind, but in L only
  // Nothing left to excuse in the notes.
  for (const std::string& n : e.notes) {
    EXPECT_EQ(n.find("all voxels of a cycle: not in"), std::string::npos) << n;
    EXPECT_EQ(n.find("candidates with cost"), std::string::npos) << n;
    EXPECT_EQ(n.find("reconstructed"), std::string::npos) << n;
  }
}

TEST(ReportData, MiniLogWithSceneExportDecodes) {
  const Episode e = parse_episode(mini_log_with_scene(), "mini.jsonl", no_csv());
  const Json d = Json::parse(report_data_json(e))["details"][0];
  ASSERT_TRUE(d["vox"].is_string());
  const auto vox = ints(d["vox"].get<std::string>(), false);
  ASSERT_EQ(vox.size(), 4u * 11u);
  // The L voxel: lane 2, layer 1, 400-900 ms, s - s0 = -14.5 .. 30.25 m, d 2..6 m, voxel 2,
  // no front agent, rear agent 9.
  EXPECT_EQ(std::vector<long long>(vox.begin() + 33, vox.end()),
            (std::vector<long long>{2, 1, 400, 900, -14500, 30250, 2000, 6000, 2, -1, 9}));
  ASSERT_EQ(d["cand"].size(), 3u);
  const Json& left = d["cand"][1];
  EXPECT_EQ(left["b"], "left");
  EXPECT_EQ(left["f"], "qp_failed");
  EXPECT_EQ(left["r"], "d QP infeasible");
  EXPECT_EQ(left["layers"], 2);
  EXPECT_EQ(left["tails"], 1);
  EXPECT_EQ(left["qps"], 4);
  EXPECT_EQ(left["sw"], 0);
  EXPECT_EQ(ints(left["seq"].get<std::string>(), false), (std::vector<long long>{0, 2}));
  EXPECT_NEAR(d["cand"][0]["sel"].get<double>(), 13.25, 1e-9);
  const auto agents = ints(d["agents"].get<std::string>(), false);
  ASSERT_EQ(agents.size(), 3u * 7u);
  // Agent 11: s - s0 = -5 m, d 0.1 m, 14 m/s, 4.5 x 1.8 m, lanes R + C, ignored in C.
  EXPECT_EQ(std::vector<long long>(agents.begin() + 14, agents.end()),
            (std::vector<long long>{11, -5000, 100, 14000, 4500, 1800, 1 + 2 + 8}));
  EXPECT_EQ(d["agents_reconstructed"], false);
}

TEST(ReportLoad, MiniLogWithExactDerivatives) {
  std::string log = kMiniLog;
  const std::string fields = "\"trajectory_fields\":[\"t\",\"x\",\"y\",\"speed\",\"s\",\"d\"]";
  log.replace(log.find(fields), fields.size(),
              fields + R"(,"derivative_fields":["s_dot","d_dot","s_ddot","d_ddot","s_jerk","d_jerk"])");
  const std::string traj_end = "[0.400,106.000,4.000,15.000,1006.000,0.000]]";
  log.insert(log.find(traj_end) + traj_end.size(),
             R"(,"derivatives":[[15.000,0.000,0.500,0.010,-1.250,0.020],[15.100,0.002,0.480,0.012,-1.200,0.030],[15.196,0.004,0.460,0.014,-1.150,-2.000]])");
  const Episode e = parse_episode(log, "mini.jsonl", no_csv());
  const CycleView& c = e.cycles[0];
  ASSERT_EQ(c.trajectory.size(), 3u);
  EXPECT_TRUE(c.exact_derivatives);
  EXPECT_DOUBLE_EQ(c.trajectory[1].s_dot, 15.1);
  EXPECT_DOUBLE_EQ(c.trajectory[2].s_ddot, 0.46);
  EXPECT_DOUBLE_EQ(c.trajectory[0].s_jerk, -1.25);
  EXPECT_DOUBLE_EQ(c.trajectory[2].d_jerk, -2.0);
  // Not the finite differences of s (which give 15 m/s everywhere).
  const Json d = Json::parse(report_data_json(e))["details"][0];
  EXPECT_EQ(d["exact"], true);
  EXPECT_EQ(ints(d["traj"][3].get<std::string>(), true), (std::vector<long long>{15000, 15100, 15196}));
  EXPECT_EQ(ints(d["traj"][8].get<std::string>(), true), (std::vector<long long>{2, 3, -200}));  // d_jerk [cm/s^3]
  for (const std::string& n : e.notes) EXPECT_EQ(n.find("finite differences"), std::string::npos) << n;
  // A row count that does not match the samples: back to finite differences.
  std::string short_log = log;
  const std::string last_row = R"(,[15.196,0.004,0.460,0.014,-1.150,-2.000])";
  short_log.erase(short_log.find(last_row), last_row.size());
  const Episode f = parse_episode(short_log, "mini.jsonl", no_csv());
  EXPECT_FALSE(f.cycles[0].exact_derivatives);
  EXPECT_NEAR(f.cycles[0].trajectory[1].s_dot, 15.0, 1e-12);
}

TEST(ReportHtml, SelfContainedAndSafe) {
  const Episode e = parse_episode(kMiniLog, "mini.jsonl", no_csv());
  const std::string html = report_html(e);
  EXPECT_EQ(html.find("@ASVP_"), std::string::npos);
  EXPECT_NE(html.find("<script>"), std::string::npos);
  EXPECT_NE(html.find("asvp-report-1"), std::string::npos);
  // No reference to anything outside the file.
  EXPECT_EQ(html.find("src=\"http"), std::string::npos);
  EXPECT_EQ(html.find("href=\"http"), std::string::npos);
  EXPECT_EQ(html.find("<script src"), std::string::npos);
  // The data block parses and holds no "</" that would end the script element.
  const std::string open = "<script type=\"application/json\" id=\"asvp-data\">";
  const std::size_t a = html.find(open);
  ASSERT_NE(a, std::string::npos);
  const std::size_t b = html.find("</script>", a);
  const std::string data = html.substr(a + open.size(), b - a - open.size());
  Json parsed;
  EXPECT_NO_THROW(parsed = Json::parse(data));
  EXPECT_TRUE(parsed.is_object());
  EXPECT_EQ(data.find("</"), std::string::npos);
  EXPECT_EQ(html, report_html(parse_episode(kMiniLog, "mini.jsonl", no_csv())));  // deterministic
}

TEST(ReportHtml, MessagesAreEscaped) {
  std::string log = kMiniLog;
  const std::string from = "\"status\":\"all_candidates_failed\"";
  log.replace(log.find(from), from.size(), from + ",\"message\":\"</script><b>x</b> & \\\"q\\\"\"");
  const Episode e = parse_episode(log, "mini.jsonl", no_csv());
  EXPECT_EQ(e.cycles[1].message, "</script><b>x</b> & \"q\"");
  const std::string html = report_html(e);
  EXPECT_EQ(count_of(html, "</script>"), 2u);  // the two of the template only
  const Json j = Json::parse(report_data_json(e));
  bool found = false;
  for (const Json& m : j["cycles"]["messages"]) found = found || m == "</script><b>x</b> & \"q\"";
  EXPECT_TRUE(found);
}

TEST(ReportData, TrajectoryColumnsAndTheReferenceLine) {
  const Episode e = parse_episode(kMiniLog, "mini.jsonl", no_csv());
  const Json d = Json::parse(report_data_json(e))["details"][0];
  ASSERT_EQ(d["traj"].size(), 9u);
  // The logged samples are every 0.2 s from 0: the time column in its short form.
  EXPECT_EQ(d["traj"][0], "=200");
  // The page puts the samples into the world with the straight reference line: x = x0 +
  // (s0 + s) cos h - d sin h, y = y0 + (s0 + s) sin h + d cos h. That must give back the logged
  // x, y (100, 103, 106 m; y 4 m).
  const double x0 = d["ref"][0].get<double>(), y0 = d["ref"][1].get<double>(), h = d["ref"][2].get<double>();
  const double s0 = d["s0"].get<double>();
  const auto s = ints(d["traj"][1].get<std::string>(), true);
  const auto dd = ints(d["traj"][2].get<std::string>(), true);
  ASSERT_EQ(s.size(), 3u);
  const double xs[3] = {100.0, 103.0, 106.0};
  for (std::size_t i = 0; i < 3; ++i) {
    const double si = s0 + static_cast<double>(s[i]) / 1000.0, di = static_cast<double>(dd[i]) / 1000.0;
    EXPECT_NEAR(x0 + si * std::cos(h) - di * std::sin(h), xs[i], 1e-3) << i;
    EXPECT_NEAR(y0 + si * std::sin(h) + di * std::cos(h), 4.0, 1e-3) << i;
  }
  // Speed along s 15 m/s in mm/s, constant: the first value, then zero differences.
  EXPECT_EQ(ints(d["traj"][3].get<std::string>(), false), (std::vector<long long>{15000, 0, 0}));
}

TEST(ReportData, IrregularSampleTimesAreListed) {
  std::string log = kMiniLog;
  const std::string from = "[0.200,103.000,4.000,15.000,1003.000,0.000]";
  log.replace(log.find(from), from.size(), "[0.150,102.250,4.000,15.000,1002.250,0.000]");
  const Json d = Json::parse(report_data_json(parse_episode(log, "mini.jsonl", no_csv())))["details"][0];
  EXPECT_EQ(ints(d["traj"][0].get<std::string>(), true), (std::vector<long long>{0, 150, 400}));
}

TEST(ReportLoad, PlanningTimesFromTheCycleCsv) {
  const std::string csv = (std::filesystem::temp_directory_path() / "asvp_test_report_cycles.csv").string();
  {
    std::ofstream f(csv);
    f << "time,x,y,plan_us,cpu_us,qps\n0.000,100,4,1234.4,1100.6,2\n0.200,103,4,2500.0,2400.0,0\n";
  }
  LoadOptions o = no_csv();
  o.cycles_csv = csv;
  const Episode e = parse_episode(kMiniLog, "mini.jsonl", o);
  std::filesystem::remove(csv);
  ASSERT_TRUE(e.cycles[0].plan_us.has_value());
  EXPECT_DOUBLE_EQ(*e.cycles[0].plan_us, 1234.4);
  ASSERT_TRUE(e.cycles[1].cpu_us.has_value());
  EXPECT_DOUBLE_EQ(*e.cycles[1].cpu_us, 2400.0);
  const Json j = Json::parse(report_data_json(e));
  EXPECT_EQ(ints(j["cycles"]["plan_us"].get<std::string>(), false), (std::vector<long long>{1234, 2500}));
  EXPECT_EQ(ints(j["cycles"]["cpu_us"].get<std::string>(), false), (std::vector<long long>{1101, 2400}));
  // Without the CSV: no times, and the page is told so (null).
  const Json none = Json::parse(report_data_json(parse_episode(kMiniLog, "mini.jsonl", no_csv())));
  EXPECT_TRUE(none["cycles"]["plan_us"].is_null());
  EXPECT_TRUE(none["cycles"]["cpu_us"].is_null());
  // A CSV that cannot be read is an error naming it.
  o.cycles_csv = "/nonexistent/cycles_seed3.csv";
  try {
    (void)parse_episode(kMiniLog, "mini.jsonl", o);
    FAIL() << "no exception";
  } catch (const std::runtime_error& ex) {
    EXPECT_NE(std::string(ex.what()).find("cycles_seed3.csv"), std::string::npos) << ex.what();
  }
}

// An open-loop case as `asvp open-loop` writes it (cases/<case>.json), cut down by hand: two
// cycles, the ego and the human driver every 0.1 s, one agent every 0.2 s.
const char* kOpenLoopCase = R"({"case":"S:v7:s0","method":"asvp","scene":"S","vehicle":7,"maneuver":"LC",
 "start_lane":2,"target_lane":3,"tracking":"perfect","error":null,"collision":null,
 "outcome":{"success":true},
 "cycles":[{"t":0.0,"status":"success","fallback":false,"behavior":"left","target_lane":3,"ego_lane":2},
           {"t":0.2,"status":"no_feasible_sequence","fallback":true,"behavior":"keep","target_lane":3,"ego_lane":2}],
 "track_columns":["t","x","y","heading","speed","accel","lane"],
 "ego_track":[[0.0,10,1,0,12,0,2],[0.1,11.2,1,0,12,0,2],[0.2,12.4,1.1,0,12,0,2]],
 "human_track":[[0.0,10,1,0,12,0,2],[0.1,11.1,1,0,11,0,2],[0.2,12.2,1,0,11,0,2]],
 "agent_columns":["t","x","y","heading","speed"],
 "agents":[{"id":512,"type":"car","length":5.5,"width":2.1,"states":[[0.0,40,1,0,10],[0.2,42,1,0,10]]}]})";

TEST(ReportLoad, OpenLoopCase) {
  const Episode e = parse_episode(kOpenLoopCase, "asvp_S_v7_s0.json", no_csv());
  EXPECT_EQ(e.kind, "open_loop");
  ASSERT_EQ(e.vehicles.size(), 3u);
  EXPECT_EQ(e.vehicles[0].role, "ego");
  EXPECT_EQ(e.vehicles[1].role, "human");
  EXPECT_EQ(e.vehicles[2].id, 512);
  EXPECT_DOUBLE_EQ(e.vehicles[2].length, 5.5);
  ASSERT_EQ(e.cycles.size(), 2u);
  EXPECT_EQ(e.cycles[0].behavior, "left");
  EXPECT_EQ(e.cycles[1].status, "no_feasible_sequence");
  EXPECT_TRUE(e.cycles[1].fallback);
  // One frame per planning instant, with the ego, the human driver and the agent.
  ASSERT_EQ(e.frames.size(), 2u);
  for (const Frame& f : e.frames) EXPECT_EQ(f.poses.size(), 3u);
  EXPECT_DOUBLE_EQ(e.frames[1].poses[0].x, 12.4);  // the ego at 0.2 s
  EXPECT_DOUBLE_EQ(e.frames[1].poses[1].x, 12.2);  // the human driver
  EXPECT_DOUBLE_EQ(e.frames[1].poses[2].x, 42.0);
  // The page gets them.
  const Json j = Json::parse(report_data_json(e));
  EXPECT_EQ(j["vehicles"]["role"], "eha");
  EXPECT_EQ(j["cycles"]["n"], 2);
  // A case that records an error is refused, naming the file and the error.
  std::string failed = kOpenLoopCase;
  failed.replace(failed.find("\"error\":null"), 12, "\"error\":\"no lane\"");
  try {
    (void)parse_episode(failed, "asvp_S_v7_s0.json", no_csv());
    FAIL() << "no exception";
  } catch (const std::runtime_error& ex) {
    EXPECT_NE(std::string(ex.what()).find("asvp_S_v7_s0.json"), std::string::npos) << ex.what();
    EXPECT_NE(std::string(ex.what()).find("no lane"), std::string::npos) << ex.what();
  }
}

// The same case with the planner's scene per cycle, as `asvp open-loop` writes it since the
// candidates were added: cycle 0 planned (two voxel layers, keep chosen, an agent ahead in C
// and one behind in C), cycle 1 had no trajectory (invalid input: nothing attempted, no
// voxels).
std::string open_loop_case_with_scene() {
  std::string s = kOpenLoopCase;
  const std::string c0 = R"({"t":0.000,"status":"success","fallback":false,"has_trajectory":true,"behavior":"keep","target_lane":2,"ego_lane":2,"agents_given":2,"message":"","ego":{"s":100.000,"d":0.100},"lanes":[[1,1,-3.500,-5.250,-1.750],[1,2,0.000,-1.750,1.750],[0,-1,3.500,1.750,5.250]],"candidates":[{"behavior":"keep","failure":"none","reason":"","cost":0.012345,"selection_cost":0.012345,"layers_used":2,"tail_removals":0,"qps_solved":2,"sequence":{"voxels":[1,0],"switch_layer":-1}},{"behavior":"left","failure":"no_lane","reason":"no left lane","cost":0.000000,"selection_cost":0.000000,"layers_used":0,"tail_removals":0,"qps_solved":0,"sequence":null},{"behavior":"right","failure":"no_sequence","reason":"blocked","cost":0.000000,"selection_cost":0.000000,"layers_used":0,"tail_removals":0,"qps_solved":0,"sequence":null}],"agents":[[512,140.000,0.000,10.000,5.500,2.100,2],[513,90.000,0.200,12.000,4.500,1.800,3]],"layers":[{"layer":0,"lt":0.000,"ut":1.000,"voxels":[[0,"R",80.000,150.000,-4.300,-2.700,-1,-1],[1,"C",95.000,130.000,-0.800,0.800,512,-1]]},{"layer":1,"lt":1.000,"ut":2.000,"voxels":[[0,"C",100.000,140.000,-0.800,0.800,512,-1]]}]})";
  const std::string c1 = R"({"t":0.200,"status":"invalid_input","fallback":false,"has_trajectory":false,"behavior":"keep","target_lane":-1,"ego_lane":-1,"agents_given":0,"message":"ego off the road","ego":{"s":0.000,"d":0.000},"lanes":[[0,-1,0.000,0.000,0.000],[0,-1,0.000,0.000,0.000],[0,-1,0.000,0.000,0.000]],"candidates":[{"behavior":"keep","failure":"not_attempted","reason":"","cost":0.000000,"selection_cost":0.000000,"layers_used":0,"tail_removals":0,"qps_solved":0,"sequence":null},{"behavior":"left","failure":"not_attempted","reason":"","cost":0.000000,"selection_cost":0.000000,"layers_used":0,"tail_removals":0,"qps_solved":0,"sequence":null},{"behavior":"right","failure":"not_attempted","reason":"","cost":0.000000,"selection_cost":0.000000,"layers_used":0,"tail_removals":0,"qps_solved":0,"sequence":null}],"agents":[],"layers":[]})";
  const std::size_t a = s.find("\"cycles\":[");
  const std::size_t b = s.find("],\n \"track_columns\"");
  s.replace(a, b - a + 1, "\"cycles\":[" + c0 + "," + c1 + "]");
  return s;
}

TEST(ReportLoad, OpenLoopCaseWithCandidatesVoxelsAndAgents) {
  const Episode e = parse_episode(open_loop_case_with_scene(), "asvp_S_v7_s0.json", no_csv());
  ASSERT_EQ(e.cycles.size(), 2u);
  const CycleView& c = e.cycles[0];
  EXPECT_TRUE(c.has_detail);
  EXPECT_TRUE(c.has_all_voxels);
  EXPECT_DOUBLE_EQ(c.ego_s, 100.0);
  EXPECT_DOUBLE_EQ(c.ego_d, 0.1);
  EXPECT_TRUE(c.lanes[0].exists);
  EXPECT_EQ(c.lanes[0].lane_index, 1);
  EXPECT_DOUBLE_EQ(c.lanes[0].d_lo, -5.25);
  EXPECT_FALSE(c.lanes[2].exists);
  ASSERT_EQ(c.voxels.size(), 3u);
  EXPECT_EQ(c.voxels[0].lane, 'R');
  EXPECT_EQ(c.voxels[2].layer, 1);
  EXPECT_DOUBLE_EQ(c.voxels[2].lt, 1.0);
  EXPECT_EQ(c.voxels[1].front_agent, 512);
  ASSERT_EQ(c.candidates.size(), 3u);
  EXPECT_EQ(c.candidates[1].failure, "no_lane");
  EXPECT_DOUBLE_EQ(c.candidates[0].cost, 0.012345);
  // The chosen sequence (keep: voxel 1 of layer 0, voxel 0 of layer 1) looked up in the layers.
  ASSERT_EQ(c.sequence.size(), 2u);
  EXPECT_DOUBLE_EQ(c.sequence[0].s_lo, 95.0);
  EXPECT_EQ(c.sequence[0].lane, 'C');
  EXPECT_DOUBLE_EQ(c.sequence[1].s_hi, 140.0);
  ASSERT_EQ(c.agents.size(), 2u);
  EXPECT_EQ(c.agents[0].id, 512);
  EXPECT_TRUE(c.agents[0].in_lane[1]);
  EXPECT_FALSE(c.agents[0].in_lane[0]);
  EXPECT_FALSE(c.agents[0].ignored_in_current);  // ahead
  EXPECT_TRUE(c.agents[1].in_lane[0] && c.agents[1].in_lane[1]);
  EXPECT_TRUE(c.agents[1].ignored_in_current);   // behind the ego in its lane
  EXPECT_FALSE(c.agents_reconstructed);
  // The cycle without a trajectory: its candidates (why), no sequence, no voxels.
  const CycleView& n = e.cycles[1];
  EXPECT_EQ(n.status, "invalid_input");
  EXPECT_TRUE(n.has_detail);
  EXPECT_TRUE(n.sequence.empty());
  EXPECT_TRUE(n.voxels.empty());
  ASSERT_EQ(n.candidates.size(), 3u);
  EXPECT_EQ(n.candidates[0].failure, "not_attempted");
  // The page gets both cycles' detail: 3 voxels and 2 sequence boxes in cycle 0, none in 1.
  const Json j = Json::parse(report_data_json(e));
  ASSERT_EQ(j["details"].size(), 2u);
  EXPECT_EQ(ints(j["details"][0]["vox"].get<std::string>(), false).size(), 3u * 11u);
  EXPECT_EQ(ints(j["details"][0]["seq"].get<std::string>(), false).size(), 2u * 11u);
  EXPECT_EQ(j["details"][0]["cand"].size(), 3u);
  EXPECT_EQ(ints(j["details"][0]["agents"].get<std::string>(), false).size(), 2u * 7u);
  EXPECT_TRUE(ints(j["details"][1]["vox"].get<std::string>(), false).empty());
  EXPECT_EQ(j["details"][1]["cand"].size(), 3u);
  EXPECT_NO_THROW((void)report_html(e));
  // The old case files (no scene) still load, with empty cycle views and a note saying so.
  const Episode old = parse_episode(kOpenLoopCase, "asvp_S_v7_s0.json", no_csv());
  EXPECT_FALSE(old.cycles[0].has_detail);
  bool noted = false;
  for (const std::string& note : old.notes) noted = noted || note.find("not in the case JSON") != std::string::npos;
  EXPECT_TRUE(noted);
}

// ------------------------------------------------------------------ derived series

TEST(ReportAnalysis, FiniteDifferencesOfPolynomials) {
  // s = 2 t + 0.5 t^2 (s_dot = 2 + t, s_ddot = 1), d = 0.1 t^3 (d_jerk = 0.6), every 0.2 s.
  std::vector<Sample> samples;
  for (int k = 0; k <= 25; ++k) {
    Sample p;
    p.t = 0.2 * k;
    p.s = 2 * p.t + 0.5 * p.t * p.t;
    p.d = 0.1 * p.t * p.t * p.t;
    p.speed = std::hypot(2 + p.t, 0.3 * p.t * p.t);
    samples.push_back(p);
  }
  // A duplicate sample at the end (Trajectory::sample always includes the duration).
  samples.push_back(samples.back());
  samples.back().t += 1e-9;
  finite_difference_derivatives(samples);
  ASSERT_EQ(samples.size(), 26u);
  for (std::size_t i = 3; i + 3 < samples.size(); ++i) {
    const double t = samples[i].t;
    // d_dot by central differences is off by h^2 d'''/6 = 0.004 m/s (a cubic); s_dot =
    // sqrt(speed^2 - d_dot^2) inherits that as d_dot * 0.004 / s_dot, and its differences
    // (s_ddot, s_jerk) the derivatives of that error e = -0.0012 t^2 / (2 + t): |e'| < 1.2e-3,
    // |e''| = 0.0096 / (2 + t)^3.
    const double d_dot_error = 0.04 * 0.6 / 6;
    EXPECT_NEAR(samples[i].s_dot, 2 + t, 1.05 * 0.3 * t * t * d_dot_error / (2 + t) + 1e-9) << t;
    EXPECT_NEAR(samples[i].d_dot, 0.3 * t * t, d_dot_error + 1e-9) << t;
    EXPECT_NEAR(samples[i].s_ddot, 1.0, 1.5e-3) << t;
    EXPECT_NEAR(samples[i].d_ddot, 0.6 * t, 1e-6) << t;
    EXPECT_NEAR(samples[i].s_jerk, 0.0, 1.2 * 0.0096 / std::pow(2 + t, 3) + 1e-6) << t;
    EXPECT_NEAR(samples[i].d_jerk, 0.6, 1e-6) << t;
  }
}

TEST(ReportAnalysis, LaneChangesAndFollowingFromFrames) {
  // Ego drives from lane 0 to lane 1 (y 0 -> 4) between t = 2 and 4 s at 10 m/s; a vehicle
  // 20 m ahead in lane 0 at the same speed (time gap 1.5 s < 3 s) until the ego leaves.
  std::string log =
      R"({"type":"header","format":"asvp-closed-loop-episode-1","seed":0,"method":"asvp","lanes":2,"lane_width":4.0,"speed_limit":20.0,"vehicles":[{"id":0,"length":5.0,"width":2.0},{"id":1,"length":5.0,"width":2.0}]})"
      "\n";
  for (int k = 0; k <= 30; ++k) {
    const double t = 0.2 * k;
    const double y = t < 2.0 ? 0.0 : t > 4.0 ? 4.0 : 2.0 * (t - 2.0);
    char buf[200];
    std::snprintf(buf, sizeof buf, R"({"type":"step","step":%d,"t":%.3f,"v":[[0,%.3f,%.3f,0,10],[1,%.3f,0,0,10]]})", k, t,
                  10 * t, y, 25 + 10 * t);
    log += std::string(buf) + "\n";
  }
  const Episode e = parse_episode(log, "lc.jsonl", no_csv());
  ASSERT_EQ(e.run.t.size(), 31u);
  EXPECT_NEAR(e.run.v_lon[10], 10.0, 1e-9);
  EXPECT_NEAR(e.run.v_lat[15], 2.0, 1e-9);
  ASSERT_EQ(e.run.lane_changes.size(), 1u);
  EXPECT_EQ(e.run.lane_changes[0].from, 0);
  EXPECT_EQ(e.run.lane_changes[0].to, 1);
  EXPECT_NEAR(e.run.lane_changes[0].t, 3.6, 1e-9);  // first |y - 4| < 1 m: y = 3.2 at 3.6 s
  ASSERT_EQ(e.run.following.size(), 1u);
  EXPECT_NEAR(e.run.following[0][0], 0.0, 1e-9);
  // Lateral overlap ends when |dy| >= 2 m: y = 2 at t = 3 s, the last following frame is 2.8 s.
  EXPECT_NEAR(e.run.following[0][1], 2.8, 1e-9);
}

// ------------------------------------------------------------------ a real closed-loop log

struct Generated {
  std::string log;
  Json header;
  std::vector<Json> steps, cycles;
};

const Generated& generated() {
  static const Generated g = [] {
    Generated out;
    ClosedLoopConfig config;
    config.sim.vehicles = 12;
    config.minutes = 20.0 / 60.0;
    PlannerController controller(*config.planner_params(), config);
    std::ostringstream episode;
    (void)run_closed_loop(config, 1, controller, &episode);
    out.log = episode.str();
    std::istringstream in(out.log);
    std::string line;
    while (std::getline(in, line)) {
      const Json j = Json::parse(line);
      if (j["type"] == "header") out.header = j;
      if (j["type"] == "step") out.steps.push_back(j);
      if (j["type"] == "cycle") out.cycles.push_back(j);
    }
    return out;
  }();
  return g;
}

TEST(ReportClosedLoop, CountsMatchTheLog) {
  const Generated& g = generated();
  ASSERT_FALSE(g.cycles.empty());
  const Episode e = parse_episode(g.log, "episode_seed1.jsonl", no_csv());
  EXPECT_EQ(e.vehicles.size(), g.header["vehicles"].size());
  ASSERT_EQ(e.frames.size(), g.steps.size());
  ASSERT_EQ(e.cycles.size(), g.cycles.size());
  for (std::size_t k = 0; k < g.steps.size(); ++k) EXPECT_EQ(e.frames[k].poses.size(), g.steps[k]["v"].size());
  for (std::size_t k = 0; k < g.cycles.size(); ++k) {
    const CycleView& c = e.cycles[k];
    EXPECT_EQ(c.sequence.size(), g.cycles[k]["voxels"].size()) << k;
    EXPECT_EQ(c.corridor.size(), g.cycles[k]["corridor"].size()) << k;
    EXPECT_EQ(c.trajectory.size(), g.cycles[k]["trajectory"].size()) << k;
    EXPECT_EQ(c.behavior, g.cycles[k]["behavior"].get<std::string>());
    ASSERT_GE(c.frame, 0);
    EXPECT_EQ(e.frames[static_cast<std::size_t>(c.frame)].step, g.cycles[k]["step"].get<long>());
  }
  // The page gets every cycle, every pose, and the boxes of every cycle.
  const Json j = Json::parse(report_data_json(e));
  EXPECT_EQ(j["cycles"]["n"].get<std::size_t>(), g.cycles.size());
  std::size_t poses = 0, expected_poses = 0;
  for (const Json& t : j["frames"]["tracks"]) poses += ints(t[2].get<std::string>(), true).size();
  for (const Json& s : g.steps) expected_poses += s["v"].size();
  EXPECT_EQ(poses, expected_poses);
  std::size_t boxes = 0, expected_boxes = 0;
  for (const Json& d : j["details"]) boxes += ints(d["seq"].get<std::string>(), false).size() / 11;
  for (const Json& c : g.cycles) expected_boxes += c["voxels"].size();
  EXPECT_EQ(boxes, expected_boxes);
  // The run series covers every frame.
  EXPECT_EQ(ints(j["run"]["t"].get<std::string>(), true).size(), g.steps.size());
}

TEST(ReportClosedLoop, TheLogHasEveryCandidateAndVoxel) {
  const Generated& g = generated();
  EXPECT_EQ(g.header["log_voxels"], "all");
  const Episode e = parse_episode(g.log, "episode_seed1.jsonl", no_csv());
  std::size_t lane_change_cycles = 0;
  for (std::size_t k = 0; k < g.cycles.size(); ++k) {
    const Json& c = g.cycles[k];
    const CycleView& v = e.cycles[k];
    ASSERT_EQ(c["candidates"].size(), 3u) << k;
    EXPECT_EQ(c["candidates"][0]["behavior"], "keep");
    EXPECT_EQ(c["candidates"][1]["behavior"], "left");
    EXPECT_EQ(c["candidates"][2]["behavior"], "right");
    EXPECT_EQ(v.candidates.size(), 3u);
    EXPECT_TRUE(v.has_all_voxels);
    EXPECT_FALSE(v.agents_reconstructed);
    EXPECT_EQ(v.agents.size(), c["agents"].size());
    std::size_t voxels = 0;
    for (const Json& layer : c["layers"]) voxels += layer["voxels"].size();
    EXPECT_EQ(v.voxels.size(), voxels) << k;
    // A successful chosen candidate: its logged sequence ("voxels", written from the sequence)
    // is the chosen candidate's voxel indices looked up in the layers (written from all voxels).
    if (c["status"] != "success" || c["fallback"].get<bool>()) continue;
    const std::string behavior = c["behavior"].get<std::string>();
    const Json* chosen = nullptr;
    for (const Json& cand : c["candidates"])
      if (cand["behavior"] == behavior) chosen = &cand;
    ASSERT_NE(chosen, nullptr);
    EXPECT_EQ((*chosen)["failure"], "none") << k;
    const Json& ids = (*chosen)["sequence"]["voxels"];
    ASSERT_EQ(ids.size(), c["voxels"].size()) << k;
    for (std::size_t i = 0; i < ids.size(); ++i) {
      const Json& box = c["voxels"][i];
      const Json& layer = c["layers"][i];
      ASSERT_EQ(layer["layer"], box["layer"]);
      const Json* row = nullptr;
      for (const Json& r : layer["voxels"])
        if (r[0] == ids[i]) row = &r;
      ASSERT_NE(row, nullptr) << k << " layer " << i;
      EXPECT_EQ((*row)[1], box["lane"]) << k << " layer " << i;
      EXPECT_DOUBLE_EQ((*row)[2].get<double>(), box["s"][0].get<double>()) << k << " layer " << i;
      EXPECT_DOUBLE_EQ((*row)[3].get<double>(), box["s"][1].get<double>()) << k << " layer " << i;
      EXPECT_DOUBLE_EQ((*row)[4].get<double>(), box["d"][0].get<double>()) << k << " layer " << i;
      EXPECT_DOUBLE_EQ((*row)[5].get<double>(), box["d"][1].get<double>()) << k << " layer " << i;
    }
    if (behavior != "keep") ++lane_change_cycles;
  }
  EXPECT_GT(lane_change_cycles, 0u) << "seed 1 should change lanes within 20 s";
}

TEST(ReportClosedLoop, TheLogHasExactDerivativesThatMatchItsSamples) {
  const Generated& g = generated();
  const Episode e = parse_episode(g.log, "episode_seed1.jsonl", no_csv());
  std::size_t compared = 0;
  for (std::size_t k = 0; k < g.cycles.size(); ++k) {
    const Json& c = g.cycles[k];
    if (c["trajectory"].empty()) continue;
    ASSERT_EQ(c["derivatives"].size(), c["trajectory"].size()) << k;
    EXPECT_TRUE(e.cycles[k].exact_derivatives) << k;
    // The logged speeds against central differences of the logged s and d, 0.2 s apart: the
    // difference quotient is off by h^2 |jerk| / 6 <= 0.04 * 2 / 6 m/s, plus the rounding of
    // the mm positions.
    const Json& tr = c["trajectory"];
    for (std::size_t i = 1; i + 1 < tr.size(); ++i) {
      const double h = tr[i + 1][0].get<double>() - tr[i - 1][0].get<double>();
      if (std::abs(h - 0.4) > 1e-6) continue;
      const double s_fd = (tr[i + 1][4].get<double>() - tr[i - 1][4].get<double>()) / h;
      const double d_fd = (tr[i + 1][5].get<double>() - tr[i - 1][5].get<double>()) / h;
      EXPECT_NEAR(c["derivatives"][i][0].get<double>(), s_fd, 0.02) << k << " sample " << i;
      EXPECT_NEAR(c["derivatives"][i][1].get<double>(), d_fd, 0.02) << k << " sample " << i;
      ++compared;
    }
  }
  EXPECT_GT(compared, 1000u);
}

TEST(ReportClosedLoop, ChosenVoxelsOnlyLogIsSmallerAndSaysSo) {
  ClosedLoopConfig config;
  config.sim.vehicles = 12;
  config.minutes = 4.0 / 60.0;
  config.log_all_voxels = false;
  PlannerController controller(*config.planner_params(), config);
  std::ostringstream episode;
  (void)run_closed_loop(config, 1, controller, &episode);
  const std::string log = episode.str();
  EXPECT_EQ(log.find("\"layers\""), std::string::npos);
  EXPECT_NE(log.find("\"log_voxels\":\"chosen\""), std::string::npos);
  EXPECT_NE(log.find("\"candidates\""), std::string::npos);
  const Episode e = parse_episode(log, "episode_seed1.jsonl", no_csv());
  ASSERT_FALSE(e.cycles.empty());
  for (const CycleView& c : e.cycles) {
    EXPECT_FALSE(c.has_all_voxels);
    EXPECT_EQ(c.candidates.size(), 3u);
  }
  bool noted = false;
  for (const std::string& n : e.notes) noted = noted || n.find("all voxels of a cycle") != std::string::npos;
  EXPECT_TRUE(noted);
  // The same first cycles with every voxel: more bytes.
  config.log_all_voxels = true;
  PlannerController again(*config.planner_params(), config);
  std::ostringstream full;
  (void)run_closed_loop(config, 1, again, &full);
  EXPECT_GT(full.str().size(), log.size());
}

TEST(ReportClosedLoop, DeterministicHtmlAndFigures) {
  const Generated& g = generated();
  const Episode a = parse_episode(g.log, "episode_seed1.jsonl", no_csv());
  const Episode b = parse_episode(g.log, "episode_seed1.jsonl", no_csv());
  EXPECT_EQ(report_html(a), report_html(b));
  const int cycle = default_cycle(a);
  ASSERT_GE(cycle, 0);
  EXPECT_EQ(st_dt_svg(a, cycle), st_dt_svg(b, cycle));
  EXPECT_EQ(run_speed_svg(a), run_speed_svg(b));
}

TEST(ReportClosedLoop, FiguresHoldTheElementsOfTheCycle) {
  const Generated& g = generated();
  const Episode e = parse_episode(g.log, "episode_seed1.jsonl", no_csv());
  const int cycle = default_cycle(e);
  ASSERT_GE(cycle, 0);
  const Json& c = g.cycles[static_cast<std::size_t>(cycle)];
  const std::string st = st_dt_svg(e, cycle);
  std::size_t voxels = 0;
  for (const Json& layer : c["layers"]) voxels += layer["voxels"].size();
  EXPECT_EQ(count_of(st, "class='voxel'"), voxels);
  EXPECT_EQ(count_of(st, "class='seq'"), c["voxels"].size());
  EXPECT_EQ(count_of(st, "class='corridor'"), c["corridor"].size());
  EXPECT_EQ(count_of(st, "class='plan'"), 3u + 1u);  // s(t) in three lanes, d(t)
  const std::string bev = birdseye_svg(e, cycle);
  std::size_t frame = 0;
  for (std::size_t k = 0; k < g.steps.size(); ++k)
    if (g.steps[k]["step"] == c["step"]) frame = k;
  EXPECT_EQ(count_of(bev, "class='vehicle'"), g.steps[frame]["v"].size());
  EXPECT_EQ(count_of(bev, "class='trajectory'"), 1u);
  const std::string prof = profiles_svg(e, cycle);
  EXPECT_EQ(count_of(prof, "class='limit'"), 12u);  // two per panel
  EXPECT_EQ(count_of(prof, "class='curve'"), 6u);
}

TEST(ReportClosedLoop, WriteFiguresWritesEveryView) {
  const Generated& g = generated();
  const Episode e = parse_episode(g.log, "episode_seed1.jsonl", no_csv());
  const std::string dir = (std::filesystem::temp_directory_path() / "asvp_test_report_figures").string();
  std::filesystem::remove_all(dir);
  FigureOptions fo;
  fo.png = "none";
  std::string note;
  const auto files = write_figures(e, dir, fo, &note);
  const int cycle = default_cycle(e);
  const std::string tag = "_cycle" + std::to_string(cycle);
  // No planning times without the CSV: no planning-time figure.
  const std::vector<std::string> expected = {"birdseye" + tag + ".svg", "st_dt" + tag + ".svg", "profiles" + tag + ".svg",
                                             "run_speed.svg"};
  ASSERT_EQ(files.size(), expected.size());
  for (std::size_t k = 0; k < files.size(); ++k) {
    EXPECT_EQ(std::filesystem::path(files[k]).filename().string(), expected[k]);
    std::ifstream f(files[k]);
    std::stringstream ss;
    ss << f.rdbuf();
    EXPECT_EQ(ss.str().rfind("<svg", 0), 0u) << files[k];
    EXPECT_NE(ss.str().find("</svg>"), std::string::npos) << files[k];
  }
  EXPECT_NE(note.find("--png none"), std::string::npos) << note;
  std::filesystem::remove_all(dir);
}

// ------------------------------------------------------------------ a plan result

TEST(ReportPlan, ResultJsonCounts) {
  const auto snap = data::load_snapshot(std::string(ASVP_SOURCE_DIR) + "/examples/02_slow_leader_free_left.json");
  ASSERT_TRUE(snap) << snap.error().message;
  Planner planner(snap->params);
  const PlanResult r = planner.plan(snap->input);
  ASSERT_TRUE(r.has_trajectory());
  data::ResultJsonOptions jo;
  jo.s_offset = snap->s_offset;
  const Episode e = parse_episode(data::result_to_json(r, jo), "result.json", no_csv());
  EXPECT_EQ(e.kind, "plan");
  ASSERT_EQ(e.cycles.size(), 1u);
  const CycleView& c = e.cycles[0];
  std::size_t voxels = 0;
  for (const auto& layer : r.voxels.layers) voxels += layer.voxels.size();
  EXPECT_TRUE(c.has_all_voxels);
  EXPECT_EQ(c.voxels.size(), voxels);
  EXPECT_EQ(c.agents.size(), r.scene.agents.size());
  EXPECT_EQ(e.vehicles.size(), r.scene.agents.size() + 1);
  ASSERT_EQ(c.candidates.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(c.candidates[k].failure, to_string(r.candidates[k].failure));
    EXPECT_EQ(c.candidates[k].reason, r.candidates[k].reason);
  }
  const Candidate& chosen = r.candidates[static_cast<std::size_t>(r.behavior)];
  ASSERT_TRUE(chosen.sequence.has_value());
  EXPECT_EQ(c.sequence.size(), chosen.sequence->voxels.size());
  EXPECT_EQ(c.corridor.size(), chosen.corridor.segments.size());
  EXPECT_TRUE(c.exact_derivatives);
  // The prediction "replay": one frame per 0.2 s of the plan, every vehicle in each.
  EXPECT_EQ(e.frames.size(), static_cast<std::size_t>(std::floor(r.trajectory.duration() / 0.2 + 1e-9)) + 1);
  for (const Frame& f : e.frames) EXPECT_EQ(f.poses.size(), r.scene.agents.size() + 1);
  // Exported: every voxel, every candidate.
  const Json j = Json::parse(report_data_json(e));
  ASSERT_EQ(j["details"].size(), 1u);
  EXPECT_EQ(ints(j["details"][0]["vox"].get<std::string>(), false).size(), 11 * voxels);
  EXPECT_EQ(j["details"][0]["cand"].size(), 3u);
  const std::string st = st_dt_svg(e, 0);
  EXPECT_EQ(count_of(st, "class='voxel'"), voxels);
  EXPECT_EQ(count_of(st, "class='seq'"), chosen.sequence->voxels.size());
}

}  // namespace
}  // namespace asvp::eval::report
