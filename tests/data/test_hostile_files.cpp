// Hostile files at the data readers' entries: truncated and malformed documents, overflowing
// numbers, deep nesting, binary garbage, degenerate geometry, unsorted and repeated time
// stamps, thousands of vehicles; and hostile snapshots carried through to the planner, whose
// status must name the field. Every case asserts the error text (what and where).
//
// Tests whose name starts with KnownBug document defects found by this suite (number overflow
// without a field, duplicate JSON keys, absurd lanelet lengths, highD ids colliding with split
// tracks, I-80 frames beyond int); all are fixed in the readers and the tests keep them fixed.
#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

#include "asvp/data/citysim.hpp"
#include "asvp/data/commonroad.hpp"
#include "asvp/data/highd.hpp"
#include "asvp/data/i80_pairs.hpp"
#include "asvp/data/ngsim.hpp"
#include "asvp/data/snapshot.hpp"
#include "asvp/planner.hpp"

namespace {

using namespace asvp::data;
using asvp::Planner;
using asvp::PlanResult;
using asvp::Status;

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

template <class T>
std::string error_of(const Expected<T>& e) {
  return e ? std::string("<no error>") : e.error().message;
}

#define EXPECT_ERROR_CONTAINS(expected, part)                                                \
  do {                                                                                       \
    const std::string message_ = error_of(expected);                                         \
    EXPECT_TRUE(contains(message_, part)) << "error \"" << message_ << "\" lacks \"" << (part) << "\""; \
  } while (0)

PlanResult plan(const Snapshot& snap) {
  Planner planner(snap.params);
  return planner.plan(snap.input);
}

// ------------------------------------------------------------------ JSON snapshots

const std::string kStraight = R"({"road": {"lanes": 3, "lane_width": 3.5},
  "ego": {"lane": 1, "s": 0, "d": 0, "speed": 15},
  "agents": [{"id": 1, "lane": 1, "s": 30, "speed": 10}, {"id": 2, "lane": 2, "s": -20, "speed": 12}]})";

TEST(HostileSnapshot, TheBaseDocumentParses) { ASSERT_TRUE(parse_snapshot(kStraight)) << error_of(parse_snapshot(kStraight)); }

TEST(HostileSnapshot, EveryTruncationIsAMalformedJsonErrorWithLineAndColumn) {
  for (std::size_t cut = 0; cut + 1 < kStraight.size(); ++cut) {
    const auto r = parse_snapshot(std::string_view(kStraight).substr(0, cut));
    ASSERT_FALSE(r) << "truncated at " << cut << " parsed";
    EXPECT_ERROR_CONTAINS(r, "malformed JSON: parse error at line ");
    EXPECT_ERROR_CONTAINS(r, "column ");
  }
}

TEST(HostileSnapshot, GarbageAndEncodingErrorsAreMalformedJson) {
  const std::string cases[] = {
      "",
      "\x89PNG\r\n\x1a\n",
      std::string("{\"road\"\0: 1}", 12),
      "{\"name\": \"\xff\xfe\"}",
      "{\"road\": {\"lanes\": 3, \"lane_width\": NaN}}",
      "{\"road\": {\"lanes\": 3, \"lane_width\": Infinity}}",
      "{'road': 1}",
  };
  for (const std::string& text : cases) {
    const auto r = parse_snapshot(text);
    ASSERT_FALSE(r);
    EXPECT_ERROR_CONTAINS(r, "malformed JSON: parse error at line 1, column ");
  }
}

TEST(HostileSnapshot, DeepNestingIsAnErrorNotAStackOverflow) {
  const std::string arrays = std::string(100000, '[') + std::string(100000, ']');
  EXPECT_ERROR_CONTAINS(parse_snapshot(arrays), "document: expected an object, got an array");
  std::string objects;
  for (int i = 0; i < 100000; ++i) objects += "{\"road\":";
  objects += "1";
  for (int i = 0; i < 100000; ++i) objects += "}";
  EXPECT_ERROR_CONTAINS(parse_snapshot(objects), "road.lanes: missing (required)");
}

TEST(HostileSnapshot, OutOfRangeNumbersNameTheField) {
  const auto big_id = parse_snapshot(R"({"road": {"lanes": 3, "lane_width": 3.5}, "ego": {"lane": 1, "s": 0, "speed": 15},
    "agents": [{"id": 1e10, "lane": 1, "s": 30, "speed": 10}]})");
  EXPECT_ERROR_CONTAINS(big_id, "agents[0].id: expected an integer, got 10000000000");
  const auto frac_lane = parse_snapshot(R"({"road": {"lanes": 3, "lane_width": 3.5}, "ego": {"lane": 1.5, "s": 0, "speed": 15}})");
  EXPECT_ERROR_CONTAINS(frac_lane, "ego.lane: expected an integer, got 1.5");
  const auto many_lanes = parse_snapshot(R"({"road": {"lanes": 1001, "lane_width": 3.5}, "ego": {"lane": 1, "s": 0, "speed": 15}})");
  EXPECT_ERROR_CONTAINS(many_lanes, "road.lanes: at most 1000 lanes, got 1001");
  const auto neg_speed = parse_snapshot(R"({"road": {"lanes": 3, "lane_width": 3.5}, "ego": {"lane": 1, "s": 0, "speed": 15},
    "agents": [{"id": 1, "lane": 1, "s": 30, "speed": -0.5}]})");
  EXPECT_ERROR_CONTAINS(neg_speed, "agents[0].speed: must be >= 0, got -0.5");
  const auto zero_len = parse_snapshot(R"({"road": {"lanes": 3, "lane_width": 3.5}, "ego": {"lane": 1, "s": 0, "speed": 15, "length": 0}})");
  EXPECT_ERROR_CONTAINS(zero_len, "ego.length: must be > 0, got 0");
}

// A number beyond double range (1e999) escapes as an internal exception: the message names
// neither the field nor the position.
TEST(KnownBugHostileSnapshot, NumberOverflowIsReportedAsMalformedJsonOrNamesTheField) {
  const auto r = parse_snapshot(R"({"road": {"lanes": 3, "lane_width": 3.5}, "ego": {"lane": 1, "s": 0, "speed": 1e999}})");
  ASSERT_FALSE(r);
  EXPECT_FALSE(contains(error_of(r), "unexpected error")) << error_of(r);
  EXPECT_TRUE(contains(error_of(r), "ego.speed") || contains(error_of(r), "malformed JSON")) << error_of(r);
}

// The same key twice in one object: one of the values is dropped silently (the reader's rule is
// that nothing passes silently).
TEST(KnownBugHostileSnapshot, DuplicateKeysAreErrors) {
  const auto r = parse_snapshot(R"({"road": {"lanes": 3, "lane_width": 3.5}, "road": {"lanes": 2, "lane_width": 3.5},
    "ego": {"lane": 1, "s": 0, "speed": 15}})");
  EXPECT_FALSE(r) << "duplicate \"road\" accepted";
  EXPECT_ERROR_CONTAINS(r, "road");
}

TEST(HostileSnapshot, ThousandsOfAgentsParseAndPlan) {
  std::string doc = R"({"road": {"lanes": 3, "lane_width": 3.5}, "ego": {"lane": 1, "s": 0, "speed": 15}, "agents": [)";
  for (int i = 0; i < 5000; ++i) {
    // Appended piece by piece: g++ 12 reports a false -Wrestrict on the chained operator+.
    if (i) doc += ',';
    doc += "{\"id\": ";
    doc += std::to_string(i);
    doc += ", \"lane\": ";
    doc += std::to_string(i % 3);
    doc += ", \"s\": ";
    doc += std::to_string(20 + 10 * (i / 3));
    doc += ", \"speed\": 12}";
  }
  doc += "]}";
  const auto snap = parse_snapshot(doc);
  ASSERT_TRUE(snap) << error_of(snap);
  EXPECT_EQ(snap->input.agents.size(), 5000u);
  const PlanResult r = plan(*snap);
  EXPECT_TRUE(r.has_trajectory()) << r.message;
}

// What the reader accepts but the planner must reject: the planner's status names the field.
TEST(HostileSnapshot, DuplicateAgentIdsReachThePlannerAsInvalidAgent) {
  const auto snap = parse_snapshot(R"({"road": {"lanes": 3, "lane_width": 3.5}, "ego": {"lane": 1, "s": 0, "speed": 15},
    "agents": [{"id": 4, "lane": 1, "s": 30, "speed": 10}, {"id": 4, "lane": 2, "s": 60, "speed": 10}]})");
  ASSERT_TRUE(snap) << error_of(snap);
  const PlanResult r = plan(*snap);
  EXPECT_EQ(r.status, Status::kInvalidAgent);
  EXPECT_TRUE(contains(r.message, "agents[1] (id 4).id repeats an earlier agent's id")) << r.message;
  EXPECT_TRUE(r.fallback && r.has_trajectory());
}

TEST(HostileSnapshot, AnAgentOnTopOfTheEgoReachesThePlannerAsInvalidAgent) {
  const auto snap = parse_snapshot(R"({"road": {"lanes": 3, "lane_width": 3.5}, "ego": {"lane": 1, "s": 0, "speed": 15},
    "agents": [{"id": 8, "lane": 1, "s": 1.0, "d": 0.2, "speed": 15}]})");
  ASSERT_TRUE(snap) << error_of(snap);
  const PlanResult r = plan(*snap);
  EXPECT_EQ(r.status, Status::kInvalidAgent);
  EXPECT_TRUE(contains(r.message, "agents[0] (id 8) overlaps the ego at t = 0")) << r.message;
  EXPECT_TRUE(r.fallback && r.has_trajectory());
}

TEST(HostileSnapshot, DegenerateGeneralLanesReachThePlannerAsInvalidRoad) {
  const auto repeated = parse_snapshot(R"({"road": {"lanes": [{"centre": [[0, 0], [50, 0], [50, 0], [100, 0]], "width": 3.5}]},
    "ego": {"x": 10, "y": 0, "speed": 15}})");
  ASSERT_TRUE(repeated) << error_of(repeated);
  const PlanResult r = plan(*repeated);
  EXPECT_EQ(r.status, Status::kInvalidRoad);
  EXPECT_TRUE(contains(r.message, "road.lanes[0].centre[2] repeats the previous point")) << r.message;
  EXPECT_FALSE(r.has_trajectory());

  const auto one_point = parse_snapshot(R"({"road": {"lanes": [{"centre": [[0, 0]], "width": 3.5}]},
    "ego": {"x": 10, "y": 0, "speed": 15}})");
  EXPECT_ERROR_CONTAINS(one_point, "road.lanes[0].centre: expected an array of at least two [x, y] points, got 1 points");
  const auto bad_point = parse_snapshot(R"({"road": {"lanes": [{"centre": [[0, 0], [1]], "width": 3.5}]},
    "ego": {"x": 10, "y": 0, "speed": 15}})");
  EXPECT_ERROR_CONTAINS(bad_point, "road.lanes[0].centre[1]: expected a point [x, y]");
  const auto bad_link = parse_snapshot(R"({"road": {"lanes": [{"centre": [[0, 0], [100, 0]], "width": 3.5, "left": 5}]},
    "ego": {"x": 10, "y": 0, "speed": 15}})");
  EXPECT_ERROR_CONTAINS(bad_link, "road.lanes[0].left: 5 is not the index of another lane");
}

TEST(HostileSnapshot, BadParamsReachThePlannerAsInvalidParams) {
  struct Case {
    const char* params;
    const char* message;
  };
  for (const Case& c : {Case{R"({"v_max": -1})", "v_max = -1: must be > 0"},
                        Case{R"({"time_knots": [0, 1, 1]})", "time_knots[2] = 1: knots must increase strictly"},
                        Case{R"({"min_layers": 0})", "min_layers = 0: must be >= 1"}}) {
    const auto snap = parse_snapshot(std::string(R"({"road": {"lanes": 3, "lane_width": 3.5},
      "ego": {"lane": 1, "s": 0, "speed": 15}, "params": )") + c.params + "}");
    ASSERT_TRUE(snap) << error_of(snap);
    const PlanResult r = plan(*snap);
    EXPECT_EQ(r.status, Status::kInvalidParams);
    EXPECT_EQ(r.message, c.message);
    EXPECT_FALSE(r.has_trajectory());
  }
  const auto not_a_field = parse_snapshot(R"({"road": {"lanes": 3, "lane_width": 3.5},
    "ego": {"lane": 1, "s": 0, "speed": 15}, "params": {"v_maxx": 3}})");
  EXPECT_ERROR_CONTAINS(not_a_field, "params.v_maxx: unknown key");
  const auto not_finite = parse_snapshot(R"({"road": {"lanes": 3, "lane_width": 3.5},
    "ego": {"lane": 1, "s": 0, "speed": 15}, "params": {"v_max": "inf"}})");
  EXPECT_ERROR_CONTAINS(not_finite, "params.v_max");
}

// ------------------------------------------------------------------ CommonRoad

std::string lanelet(int id, double x0, double x1, double y_right = 0.0, double y_left = 4.0) {
  auto p = [](double x, double y) {
    return "<point><x>" + std::to_string(x) + "</x><y>" + std::to_string(y) + "</y></point>";
  };
  return "<lanelet id=\"" + std::to_string(id) + "\"><leftBound>" + p(x0, y_left) + p(x1, y_left) +
         "</leftBound><rightBound>" + p(x0, y_right) + p(x1, y_right) + "</rightBound></lanelet>";
}

std::string state(const char* tag, double t, double x, double y = 2.0, double v = 10.0) {
  return std::string("<") + tag + "><position><point><x>" + std::to_string(x) + "</x><y>" + std::to_string(y) +
         "</y></point></position><orientation><exact>0</exact></orientation><time><exact>" + std::to_string(t) +
         "</exact></time><velocity><exact>" + std::to_string(v) + "</exact></velocity></" + tag + ">";
}

std::string obstacle(int id, const std::string& states, double length = 4.5, double width = 1.8) {
  return "<dynamicObstacle id=\"" + std::to_string(id) + "\"><type>car</type><shape><rectangle><length>" +
         std::to_string(length) + "</length><width>" + std::to_string(width) + "</width></rectangle></shape>" +
         states + "</dynamicObstacle>";
}

std::string scenario(const std::string& body, const char* dt = "0.1") {
  return std::string("<commonRoad benchmarkID=\"T\" commonRoadVersion=\"2020a\" timeStepSize=\"") + dt + "\">" + body +
         "</commonRoad>";
}

const std::string kProblem =
    "<planningProblem id=\"1\">" + state("initialState", 0, 20.0, 2.0, 12.0) + "</planningProblem>";

TEST(HostileCommonRoad, TheBaseScenarioParsesAndPlans) {
  const std::string xml = scenario(lanelet(1, 0, 200) + obstacle(7, state("initialState", 0, 60.0)) + kProblem);
  const auto scene = parse_commonroad(xml, "t.xml");
  ASSERT_TRUE(scene) << error_of(scene);
  const auto snap = snapshot_at(*scene, 0);
  ASSERT_TRUE(snap) << error_of(snap);
  EXPECT_EQ(plan(*snap).status, Status::kSuccess);
}

TEST(HostileCommonRoad, EveryTruncationIsAnErrorWithTheOrigin) {
  const std::string xml = scenario(lanelet(1, 0, 200) + obstacle(7, state("initialState", 0, 60.0)) + kProblem);
  int malformed = 0;
  for (std::size_t cut = 0; cut + 1 < xml.size(); cut += 3) {
    const auto r = parse_commonroad(std::string_view(xml).substr(0, cut), "cut.xml");
    ASSERT_FALSE(r) << "truncated at " << cut << " parsed";
    EXPECT_ERROR_CONTAINS(r, "cut.xml: ");
    malformed += contains(error_of(r), "malformed XML at offset ") ? 1 : 0;
  }
  EXPECT_GT(malformed, 0);
}

TEST(HostileCommonRoad, MalformedAndForeignDocumentsAreNamed) {
  EXPECT_ERROR_CONTAINS(parse_commonroad("", "e.xml"), "e.xml: malformed XML at offset 0");
  EXPECT_ERROR_CONTAINS(parse_commonroad("<a><b></a>", "m.xml"), "m.xml: malformed XML at offset ");
  EXPECT_ERROR_CONTAINS(parse_commonroad("<osm/>", "f.xml"), "f.xml: missing root element <commonRoad> (found <osm>)");
  EXPECT_ERROR_CONTAINS(parse_commonroad("\x89PNG\r\n", "b.xml"), "b.xml: ");
  EXPECT_ERROR_CONTAINS(parse_commonroad(scenario(""), "n.xml"), "n.xml: no <lanelet> elements");
}

TEST(HostileCommonRoad, BadTimeStepSizesAreNamedWithTheValue) {
  for (const char* dt : {"0", "-0.1", "nan", "inf", "fast", ""}) {
    const auto r = parse_commonroad(scenario(lanelet(1, 0, 100), dt), "dt.xml");
    EXPECT_ERROR_CONTAINS(r, std::string("attribute timeStepSize: expected a positive number, got \"") + dt + "\"");
  }
}

TEST(HostileCommonRoad, BadNumbersNameTheElement) {
  std::string bad = lanelet(1, 0, 100);
  bad.replace(bad.find("<x>0.000000</x>"), 15, "<x>nan</x>");
  EXPECT_ERROR_CONTAINS(parse_commonroad(scenario(bad), "x.xml"),
                        "lanelet 1: <leftBound> point 0: <x>: expected a finite number, got \"nan\"");
  std::string words = lanelet(1, 0, 100);
  words.replace(words.find("<y>4.000000</y>"), 15, "<y>1e999</y>");
  EXPECT_ERROR_CONTAINS(parse_commonroad(scenario(words), "y.xml"), "<y>: expected a finite number, got \"1e999\"");
  const std::string one_point =
      "<lanelet id=\"3\"><leftBound><point><x>0</x><y>4</y></point></leftBound><rightBound><point><x>0</x><y>0</y>"
      "</point><point><x>9</x><y>0</y></point></rightBound></lanelet>";
  EXPECT_ERROR_CONTAINS(parse_commonroad(scenario(one_point), "p.xml"),
                        "lanelet 3: <leftBound>: expected at least 2 <point>, got 1");
}

TEST(HostileCommonRoad, DuplicateIdsAndBadShapesAreNamed) {
  EXPECT_ERROR_CONTAINS(parse_commonroad(scenario(lanelet(1, 0, 100) + lanelet(1, 100, 200)), "d.xml"),
                        "d.xml: lanelet 1: duplicate lanelet id");
  const std::string two = obstacle(7, state("initialState", 0, 10.0)) + obstacle(7, state("initialState", 0, 40.0));
  EXPECT_ERROR_CONTAINS(parse_commonroad(scenario(lanelet(1, 0, 100) + two), "o.xml"),
                        "o.xml: dynamicObstacle 7: duplicate obstacle id");
  for (auto size : {std::pair{0.0, 1.8}, std::pair{4.5, -1.0}}) {
    const std::string ob = obstacle(9, state("initialState", 0, 10.0), size.first, size.second);
    EXPECT_ERROR_CONTAINS(parse_commonroad(scenario(lanelet(1, 0, 100) + ob), "s.xml"),
                          "dynamicObstacle 9: <shape>: length and width must be > 0");
  }
}

TEST(HostileCommonRoad, TimeStampsUnsortedRepeatedAndFractional) {
  // Unsorted states are sorted by step.
  const std::string unsorted = obstacle(
      5, state("initialState", 0, 10.0) + "<trajectory>" + state("state", 3, 13.0) + state("state", 1, 11.0) +
             state("state", 2, 12.0) + "</trajectory>");
  const auto scene = parse_commonroad(scenario(lanelet(1, 0, 100) + unsorted), "u.xml");
  ASSERT_TRUE(scene) << error_of(scene);
  ASSERT_EQ(scene->vehicles.size(), 1u);
  const auto& states = scene->vehicles[0].states;
  ASSERT_EQ(states.size(), 4u);
  for (std::size_t i = 0; i < states.size(); ++i) {
    EXPECT_EQ(states[i].step, static_cast<int>(i));
    EXPECT_DOUBLE_EQ(states[i].x, 10.0 + static_cast<double>(i));
  }
  // A repeated step is an error naming it; so is a fractional one.
  const std::string repeated =
      obstacle(5, state("initialState", 0, 10.0) + "<trajectory>" + state("state", 2, 12.0) + state("state", 2, 12.5) +
                      "</trajectory>");
  EXPECT_ERROR_CONTAINS(parse_commonroad(scenario(lanelet(1, 0, 100) + repeated), "r.xml"),
                        "r.xml: dynamicObstacle 5: two states at time step 2");
  const std::string fractional = obstacle(5, state("initialState", 0, 10.0) + "<trajectory>" +
                                                 state("state", 1.5, 12.0) + "</trajectory>");
  EXPECT_ERROR_CONTAINS(parse_commonroad(scenario(lanelet(1, 0, 100) + fractional), "f.xml"),
                        "dynamicObstacle 5: <trajectory> state 0: <time><exact>: expected a whole time step, got 1.5");
}

TEST(HostileCommonRoad, DegenerateLaneletsReachThePlannerAsInvalidRoad) {
  // Coincident bounds: a lane of zero width.
  {
    const auto scene = parse_commonroad(scenario(lanelet(1, 0, 200, 2.0, 2.0) + kProblem), "w.xml");
    ASSERT_TRUE(scene) << error_of(scene);
    const auto snap = snapshot_at(*scene, 0);
    ASSERT_TRUE(snap) << error_of(snap);
    const PlanResult r = plan(*snap);
    EXPECT_EQ(r.status, Status::kInvalidRoad);
    EXPECT_TRUE(contains(r.message, "road.lanes[0].width[0]")) << r.message;
    EXPECT_TRUE(contains(r.message, "must be a positive number")) << r.message;
  }
  // A lanelet of zero length: its centre collapses to one point.
  {
    const auto scene = parse_commonroad(scenario(lanelet(1, 50, 50) + kProblem), "z.xml");
    ASSERT_TRUE(scene) << error_of(scene);
    const auto snap = snapshot_at(*scene, 0);
    ASSERT_TRUE(snap) << error_of(snap);
    const PlanResult r = plan(*snap);
    EXPECT_EQ(r.status, Status::kInvalidRoad);
    EXPECT_TRUE(contains(r.message, "road.lanes[0].centre has fewer than 2 points")) << r.message;
  }
}

TEST(HostileCommonRoad, AnObstacleOnTopOfTheEgoReachesThePlannerAsInvalidAgent) {
  const std::string xml = scenario(lanelet(1, 0, 200) + obstacle(7, state("initialState", 0, 21.0)) + kProblem);
  const auto scene = parse_commonroad(xml, "t.xml");
  ASSERT_TRUE(scene) << error_of(scene);
  const auto snap = snapshot_at(*scene, 0);
  ASSERT_TRUE(snap) << error_of(snap);
  const PlanResult r = plan(*snap);
  EXPECT_EQ(r.status, Status::kInvalidAgent);
  EXPECT_TRUE(contains(r.message, "(id 7) overlaps the ego at t = 0")) << r.message;
  EXPECT_TRUE(r.fallback && r.has_trajectory());
}

TEST(HostileCommonRoad, ThousandsOfObstaclesParse) {
  std::string body = lanelet(1, 0, 20000);
  for (int i = 0; i < 2000; ++i) body += obstacle(100 + i, state("initialState", 0, 100.0 + 9.0 * i));
  const auto scene = parse_commonroad(scenario(body + kProblem), "many.xml");
  ASSERT_TRUE(scene) << error_of(scene);
  EXPECT_EQ(scene->vehicles.size(), 2000u);
  const auto snap = snapshot_at(*scene, 0);
  ASSERT_TRUE(snap) << error_of(snap);
  EXPECT_EQ(snap->input.agents.size(), 2000u);
  EXPECT_TRUE(plan(*snap).has_trajectory());
}

// A lanelet 1e12 m long: the smoothing resamples every metre and asks for 1e12 points
// (std::bad_alloc, reported as "unexpected error" without the lanelet); at 1e300 m the point
// count overflows size_t (undefined behaviour; today the lane silently keeps 2 points).
TEST(KnownBugHostileCommonRoad, AbsurdlyLongLaneletsAreNamed) {
  for (double length : {1e12, 1e300}) {
    const auto r = parse_commonroad(scenario(lanelet(1, 0, length)), "long.xml");
    SCOPED_TRACE(length);
    EXPECT_FALSE(r) << "a lanelet of " << length << " m accepted";
    EXPECT_FALSE(contains(error_of(r), "unexpected error")) << error_of(r);
    EXPECT_ERROR_CONTAINS(r, "lanelet 1");
  }
}

// ------------------------------------------------------------------ NGSIM

std::string ngsim_row(int id, int frame, double local_x, double local_y, int lane = 2, double length = 15.0,
                      double width = 6.0) {
  // Vehicle_ID Frame_ID Total_Frames Global_Time Local_X Local_Y Global_X Global_Y v_Length
  // v_Width v_Class v_Vel v_Acc Lane_ID Preceding Following Space_Headway Time_Headway
  return std::to_string(id) + " " + std::to_string(frame) + " 100 0 " + std::to_string(local_x) + " " +
         std::to_string(local_y) + " 0 0 " + std::to_string(length) + " " + std::to_string(width) + " 2 40 0 " +
         std::to_string(lane) + " 0 0 0 0\n";
}

TEST(HostileNgsim, MalformedRowsNameLineAndColumn) {
  EXPECT_ERROR_CONTAINS(parse_ngsim("", "n.txt"), "n.txt: empty file");
  EXPECT_ERROR_CONTAINS(parse_ngsim("\n \n\t\n", "n.txt"), "n.txt: empty file");
  const std::string good = ngsim_row(1, 10, 6.0, 100.0);
  EXPECT_ERROR_CONTAINS(parse_ngsim(good + good.substr(0, good.size() / 2), "n.txt"),
                        "n.txt:2: expected at least 18 columns, got ");
  std::string nan_row = good;
  nan_row.replace(nan_row.find("6.000000"), 8, "nan");
  EXPECT_ERROR_CONTAINS(parse_ngsim(nan_row, "n.txt"), "n.txt:1: column Local_X: expected a number, got \"nan\"");
  EXPECT_ERROR_CONTAINS(parse_ngsim(ngsim_row(1, 10, 6.0, 100.0, 2, 0.0), "n.txt"), "n.txt:1: column v_Length: must be > 0");
  EXPECT_ERROR_CONTAINS(parse_ngsim(ngsim_row(100000, 10, 6.0, 100.0), "n.txt"),
                        "n.txt:1: column Vehicle_ID: expected 0 .. 99999, got 100000");
  EXPECT_ERROR_CONTAINS(parse_ngsim("Vehicle_ID,Frame_ID\n1,2\n", "h.csv"), "h.csv:1: missing column Local_X");
}

TEST(HostileNgsim, UnsortedRepeatedAndGappedFramesGiveSortedUniqueTracks) {
  // Frames 12, 10, 11, 11 (repeated), then 20, 21 after a gap: two tracks, ids 5 and 100005.
  const std::string text = ngsim_row(5, 12, 6.0, 120.0) + ngsim_row(5, 10, 6.0, 100.0) + ngsim_row(5, 11, 6.0, 110.0) +
                           ngsim_row(5, 11, 6.0, 999.0) + ngsim_row(5, 20, 6.0, 200.0) + ngsim_row(5, 21, 6.0, 210.0);
  const auto scene = parse_ngsim(text, "g.txt");
  ASSERT_TRUE(scene) << error_of(scene);
  ASSERT_EQ(scene->vehicles.size(), 2u);
  EXPECT_EQ(scene->vehicles[0].id, 5);
  EXPECT_EQ(scene->vehicles[1].id, 100005);
  const auto& s = scene->vehicles[0].states;
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[0].step, 10);
  EXPECT_EQ(s[1].step, 11);
  EXPECT_EQ(s[2].step, 12);
  EXPECT_NEAR(s[1].x, (110.0 - 7.5) * 0.3048, 1e-9);  // the first row of a repeated frame is kept
}

// ------------------------------------------------------------------ highD

const std::string kHighdRecording = "id,frameRate,upperLaneMarkings,lowerLaneMarkings\n1,25,1;5;9,13;17;21\n";
const std::string kHighdHeader = "frame,id,x,y,width,height,xVelocity,yVelocity,xAcceleration,yAcceleration\n";

std::string highd_row(int frame, long long id, double x, double y) {
  return std::to_string(frame) + "," + std::to_string(id) + "," + std::to_string(x) + "," + std::to_string(y) +
         ",5,2,20,0,0,0\n";
}

TEST(HostileHighd, MalformedFilesNameFileLineAndColumn) {
  const std::string meta = "id,drivingDirection,class\n1,2,Car\n";
  const std::string tracks = kHighdHeader + highd_row(1, 1, 10, 14);
  EXPECT_TRUE(parse_highd(tracks, kHighdRecording, meta, "01"));
  EXPECT_ERROR_CONTAINS(parse_highd(tracks, "", meta, "01"), "01 recordingMeta: empty file");
  EXPECT_ERROR_CONTAINS(parse_highd(tracks, "id,frameRate,upperLaneMarkings,lowerLaneMarkings\n1,0,1;5,9;13\n", meta, "01"),
                        "01 recordingMeta: column frameRate: expected a positive number, got \"0\"");
  EXPECT_ERROR_CONTAINS(parse_highd(tracks, "id,frameRate,upperLaneMarkings,lowerLaneMarkings\n1,25,1,9\n", meta, "01"),
                        "fewer than two lane markings per direction");
  EXPECT_ERROR_CONTAINS(parse_highd(tracks, kHighdRecording, "id,drivingDirection\n1,3\n", "01"),
                        "01 tracksMeta:2: column drivingDirection: expected 1 or 2, got \"3\"");
  EXPECT_ERROR_CONTAINS(parse_highd(kHighdHeader + highd_row(1, 2, 10, 14), kHighdRecording, meta, "01"),
                        "01:2: column id: vehicle 2 is not in tracksMeta");
  EXPECT_ERROR_CONTAINS(parse_highd(kHighdHeader + "1,1,10,14,0,2,20,0,0,0\n", kHighdRecording, meta, "01"),
                        "01:2: column width: must be > 0");
  EXPECT_ERROR_CONTAINS(parse_highd(tracks.substr(0, tracks.size() - 6), kHighdRecording, meta, "01"),
                        "01:2: column ");
}

// Track splitting gives the k-th further track of id N the id N + k * 100000; highD ids are
// not bounded, so a split track can take the id of another vehicle.
TEST(KnownBugHostileHighd, SplitTracksNeverDuplicateAnId) {
  const std::string meta = "id,drivingDirection,class\n1,2,Car\n100001,2,Car\n";
  std::string tracks = kHighdHeader;
  for (int f : {1, 2, 5, 6}) tracks += highd_row(f, 1, 10.0 + f, 14.0);  // split at the gap 2 -> 5
  for (int f : {1, 2}) tracks += highd_row(f, 100001, 50.0 + f, 18.0);
  const auto scene = parse_highd(tracks, kHighdRecording, meta, "01");
  if (!scene) {
    EXPECT_ERROR_CONTAINS(scene, "column id");  // rejecting such ids is a fix too
    return;
  }
  std::set<int> ids;
  for (const auto& v : scene->vehicles) EXPECT_TRUE(ids.insert(v.id).second) << "vehicle id " << v.id << " twice";
}

// ------------------------------------------------------------------ CitySim

const std::string kCitysimHeader = "frameNum,carId,carCenterXft,carCenterYft,headXft,headYft,tailXft,tailYft,speed,laneId\n";

TEST(HostileCitysim, MalformedRowsNameLineAndColumn) {
  EXPECT_ERROR_CONTAINS(parse_citysim("", "c.csv"), "c.csv: empty file (expected a header line)");
  EXPECT_ERROR_CONTAINS(parse_citysim("frameNum,carId\n1,2\n", "c.csv"), "c.csv:1: missing column carCenterXft");
  EXPECT_ERROR_CONTAINS(parse_citysim(kCitysimHeader, "c.csv"), "c.csv: no data rows");
  EXPECT_ERROR_CONTAINS(parse_citysim(kCitysimHeader + "1,1,10,10,12,10,12,10,30,1\n", "c.csv"),
                        "c.csv:2: column headXft: head and tail points coincide");
  EXPECT_ERROR_CONTAINS(parse_citysim(kCitysimHeader + "1,1,10,10,20,10,0,10,inf,1\n", "c.csv"),
                        "c.csv:2: column speed: expected a number, got \"inf\"");
  EXPECT_ERROR_CONTAINS(parse_citysim(kCitysimHeader + "1.5,1,10,10,20,10,0,10,30,1\n", "c.csv"),
                        "c.csv:2: column frameNum: expected an integer, got \"1.5\"");
  EXPECT_ERROR_CONTAINS(parse_citysim(kCitysimHeader + "1,100000,10,10,20,10,0,10,30,1\n", "c.csv"),
                        "c.csv:2: column carId: expected 0 .. 99999, got 100000");
}

// ------------------------------------------------------------------ I-80 car-following pairs

const std::string kPairsHeader =
    "pair_id,time,duration,vehicle_id,frame_id,local_x,local_y,v_length,v_width,v_class,v_vel,v_acc,lane_id,"
    "preceding,space_headway,time_headway,preceding_local_y,preceding_length,preceding_width,preceding_class,"
    "preceding_vel,preceding_acc\n";

std::string pair_row(const std::string& frame, const std::string& vehicle = "1") {
  return "1-2,0,10," + vehicle + "," + frame + ",1,100,5,2,2,10,0,1,2,20,2,120,5,2,2,10,0\n";
}

TEST(HostileI80Pairs, MalformedRowsNameLineAndColumn) {
  EXPECT_ERROR_CONTAINS(parse_i80_pairs("", "p.csv"), "p.csv: empty file (expected a header line)");
  EXPECT_ERROR_CONTAINS(parse_i80_pairs("pair_id,time\n", "p.csv"), "p.csv:1: missing column duration");
  EXPECT_ERROR_CONTAINS(parse_i80_pairs(kPairsHeader, "p.csv"), "p.csv: no data rows");
  // A forward gap starts a new segment of the pair (I80Pairs.FrameGapStartsASegment); frames
  // that go back or repeat are errors.
  EXPECT_ERROR_CONTAINS(parse_i80_pairs(kPairsHeader + pair_row("10") + pair_row("9"), "p.csv"),
                        "p.csv:3: column frame_id: 9 does not follow 10");
  EXPECT_ERROR_CONTAINS(parse_i80_pairs(kPairsHeader + pair_row("10") + pair_row("10"), "p.csv"),
                        "p.csv:3: column frame_id: 10 does not follow 10");
  EXPECT_ERROR_CONTAINS(parse_i80_pairs(kPairsHeader + pair_row("10") + pair_row("11", "3"), "p.csv"),
                        "p.csv:3: column vehicle_id: 3 differs from pair 1-2's follower 1");
  EXPECT_ERROR_CONTAINS(parse_i80_pairs(kPairsHeader + pair_row("1e3x"), "p.csv"),
                        "p.csv:2: column frame_id: expected an integer, got \"1e3x\"");
}

// frame_id is read as a 64-bit integer and cast to int: 4294967297 silently becomes 1, and the
// "frames increase by 1" check overflows at INT_MAX (INT_MIN is taken as following it).
TEST(KnownBugHostileI80Pairs, FramesBeyondIntAreNamed) {
  const auto big = parse_i80_pairs(kPairsHeader + pair_row("4294967297"), "p.csv");
  EXPECT_FALSE(big) << "frame_id 4294967297 read as " << (big ? (*big)[0].samples[0].frame : 0);
  EXPECT_ERROR_CONTAINS(big, "column frame_id");
  const auto wrap = parse_i80_pairs(kPairsHeader + pair_row("2147483647") + pair_row("-2147483648"), "p.csv");
  EXPECT_FALSE(wrap) << "frame -2147483648 accepted as following 2147483647";
  EXPECT_ERROR_CONTAINS(wrap, "column frame_id");
}

}  // namespace
