// Voxel graph: lane check, costs, lane-change edges, and the exact search against brute force.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "asvp/voxel_graph.hpp"

namespace asvp {
namespace {

Scene three_lane_scene(double v0) {
  Scene scene;
  scene.ego.s_dot = v0;
  scene.lanes[0] = LaneBand{true, 0, -3.5, {-5.25, -1.75}};
  scene.lanes[1] = LaneBand{true, 1, 0.0, {-1.75, 1.75}};
  scene.lanes[2] = LaneBand{true, 2, 3.5, {1.75, 5.25}};
  return scene;
}

// The summed cost of the graph edges along `voxels` (one voxel index per layer); NaN when
// some step has no edge.
double path_cost(const VoxelGraph& graph, const std::vector<int>& voxels) {
  double sum = 0.0;
  for (std::size_t i = 1; i < voxels.size(); ++i) {
    bool found = false;
    for (const VoxelEdge& e : graph.parents[i][static_cast<std::size_t>(voxels[i])]) {
      if (e.parent == voxels[i - 1]) {
        sum += e.cost;
        found = true;
      }
    }
    if (!found) return std::numeric_limits<double>::quiet_NaN();
  }
  return sum;
}

TEST(VoxelGraph, EdgeCostIsZeroBetweenFreeLayersWhileNotSpeedClamped) {
  const PlannerParams p;
  const Scene scene = three_lane_scene(15.0);
  const VoxelSet set = generate_voxels(scene, p.effective_knots(), p);
  const VoxelGraph graph = build_voxel_graph(set, scene, p);
  ASSERT_EQ(graph.root, 1);  // R, C, L voxels per layer; C is index 1
  // v0 = 15 reaches v_max = 20 after 2.5 s: the layers starting at 0.4 .. 2.2 are unclamped.
  for (int i = 1; i <= 4; ++i) {
    const Voxel& child = set.layers[i].voxels[1];
    const Voxel& parent = set.layers[i - 1].voxels[1];
    EXPECT_NEAR(edge_cost(child, parent, p.a_s_max), 0.0, 1e-12) << "layer " << i;
  }
  // From layer 5 (tau = 3 s) the upper reach is clamped by v_max: overlap 20*3 - 2.5^2... < 2*9.
  const Voxel& c5 = set.layers[5].voxels[1];
  const Voxel& p5 = set.layers[4].voxels[1];
  const double s_max_3 = 15.0 * 2.5 + 2.5 * 2.5 + 20.0 * 0.5;  // accelerating distance at 3 s
  const double s_min_3 = 15.0 * 3.0 - 9.0;                      // braking distance at 3 s
  EXPECT_NEAR(edge_cost(c5, p5, p.a_s_max), 1.0 - (s_max_3 - s_min_3) / (2.0 * 9.0), 1e-12);
}

TEST(VoxelGraph, HalfBlockedOverlapCostsOneHalf) {
  Voxel parent, child;
  child.lt = 1.0;
  parent.s = {0.0, 10.0};
  child.s = {9.0, 20.0};          // overlap 1 = a_max * tau^2 / 2 with a_max = 2
  EXPECT_NEAR(edge_cost(child, parent, 2.0), 0.5, 1e-15);
  child.s = {10.0, 20.0};         // touching: fully blocked
  EXPECT_NEAR(edge_cost(child, parent, 2.0), 1.0, 1e-15);
}

TEST(VoxelGraph, LaneCheckAllowsOneChangeOutOfTheCurrentLane) {
  Voxel c, l, r;
  c.lane = LaneTag::kCurrent;
  l.lane = LaneTag::kLeft;
  r.lane = LaneTag::kRight;
  EXPECT_TRUE(lane_check(c, c));
  EXPECT_FALSE(lane_check(c, l));
  EXPECT_FALSE(lane_check(c, r));
  EXPECT_TRUE(lane_check(l, c));
  EXPECT_TRUE(lane_check(l, l));
  EXPECT_FALSE(lane_check(l, r));
  EXPECT_TRUE(lane_check(r, c));
  EXPECT_FALSE(lane_check(r, l));
}

TEST(VoxelGraph, FreeRoadGivesAllThreeBehavioursOverTheWholeHorizon) {
  const PlannerParams p;
  const Scene scene = three_lane_scene(15.0);
  const VoxelSet set = generate_voxels(scene, p.effective_knots(), p);
  const VoxelGraph graph = build_voxel_graph(set, scene, p);
  const auto seqs = search_sequences(set, graph);
  for (int b = 0; b < 3; ++b) {
    ASSERT_TRUE(seqs[b].has_value()) << b;
    EXPECT_EQ(seqs[b]->voxels.size(), 7u);
    EXPECT_EQ(set.layers.back().voxels[seqs[b]->voxels.back()].lane,
              target_lane(static_cast<Behavior>(b)));
  }
  EXPECT_EQ(seqs[0]->switch_layer, -1);
  // From rest laterally the reach meets the left corridor [2.7, 4.3] only at t = 2.2 s
  // (1 m while accelerating to 2 m/s in 1 s, then 2 m/s): the switch comes no earlier.
  ASSERT_GE(seqs[1]->switch_layer, 0);
  EXPECT_GE(set.layers[seqs[1]->switch_layer + 1].lt, 2.2 - 1e-12);
}

TEST(VoxelGraph, LaneChangeNeedsBothLanesFreeAroundTheSwitch) {
  const PlannerParams p;
  Scene scene = three_lane_scene(15.0);
  // A long wall of agents in the left lane alongside the ego for the whole horizon.
  for (int k = 0; k < 12; ++k) {
    FrenetAgent a;
    a.s = -20.0 + 9.0 * k;
    a.speed = 15.0;
    a.length = 5.0;
    a.d = 3.5;
    a.in_lane = {false, false, true};
    scene.agents.push_back(a);
  }
  const VoxelSet set = generate_voxels(scene, p.effective_knots(), p);
  const VoxelGraph graph = build_voxel_graph(set, scene, p);
  const auto seqs = search_sequences(set, graph);
  EXPECT_TRUE(seqs[0].has_value());
  EXPECT_FALSE(seqs[1].has_value());
  EXPECT_TRUE(seqs[2].has_value());
}

// ---- brute force against dynamic programming on random layered graphs

struct RandomGraph {
  VoxelSet set;
  VoxelGraph graph;
};

RandomGraph random_graph(std::mt19937_64& rng) {
  RandomGraph g;
  std::uniform_int_distribution<int> layers_dist(2, 6), count_dist(1, 4), lane_dist(0, 2);
  std::uniform_real_distribution<double> cost_dist(0.0, 1.0);
  std::bernoulli_distribution edge_dist(0.55);
  const int n = layers_dist(rng);
  g.set.layers.resize(n);
  for (int i = 0; i < n; ++i) {
    const int m = count_dist(rng);
    for (int j = 0; j < m; ++j) {
      Voxel v;
      v.layer = i;
      v.index = j;
      v.lane = i == 0 ? LaneTag::kCurrent : static_cast<LaneTag>(lane_dist(rng));
      g.set.layers[i].voxels.push_back(v);
    }
  }
  g.graph.root = 0;
  g.graph.parents.resize(n);
  g.graph.parents[0].resize(g.set.layers[0].voxels.size());
  for (int i = 1; i < n; ++i) {
    g.graph.parents[i].resize(g.set.layers[i].voxels.size());
    for (const Voxel& child : g.set.layers[i].voxels) {
      for (const Voxel& parent : g.set.layers[i - 1].voxels) {
        if (!lane_check(child, parent) || !edge_dist(rng)) continue;
        // Costs on a coarse grid so that ties occur and tie-breaking is exercised.
        const double cost = std::round(cost_dist(rng) * 4.0) / 4.0;
        g.graph.parents[i][child.index].push_back({parent.index, cost});
      }
    }
  }
  return g;
}

// Every root-to-(layer depth) path by depth-first enumeration; the least cost for `lane` at
// the deepest layer where one exists.
void enumerate(const RandomGraph& g, int layer, int voxel, double cost, std::vector<int>& path,
               std::vector<std::pair<double, std::vector<int>>>& out) {
  path[layer] = voxel;
  out.push_back({cost, std::vector<int>(path.begin(), path.begin() + layer + 1)});
  const int n = static_cast<int>(g.set.layers.size());
  if (layer + 1 >= n) return;
  for (const Voxel& child : g.set.layers[layer + 1].voxels) {
    for (const VoxelEdge& e : g.graph.parents[layer + 1][child.index]) {
      if (e.parent == voxel) enumerate(g, layer + 1, child.index, cost + e.cost, path, out);
    }
  }
}

TEST(VoxelGraph, DynamicProgrammingMatchesBruteForceOnRandomGraphs) {
  for (std::uint64_t seed : {1u, 2u, 3u, 42u}) {
    std::mt19937_64 rng(seed);
    for (int trial = 0; trial < 500; ++trial) {
      const RandomGraph g = random_graph(rng);
      std::vector<std::pair<double, std::vector<int>>> paths;
      std::vector<int> path(g.set.layers.size(), -1);
      enumerate(g, 0, 0, 0.0, path, paths);
      const auto seqs = search_sequences(g.set, g.graph);
      for (Behavior b : {Behavior::kKeep, Behavior::kLeft, Behavior::kRight}) {
        const LaneTag lane = target_lane(b);
        int deepest = -1;
        double best = std::numeric_limits<double>::infinity();
        for (const auto& [cost, p] : paths) {
          const int depth = static_cast<int>(p.size()) - 1;
          if (g.set.layers[depth].voxels[p.back()].lane != lane) continue;
          if (depth > deepest || (depth == deepest && cost < best)) {
            deepest = depth;
            best = cost;
          }
        }
        const auto& seq = seqs[static_cast<int>(b)];
        ASSERT_EQ(seq.has_value(), deepest >= 0) << "seed " << seed << " trial " << trial;
        if (!seq) continue;
        ASSERT_EQ(static_cast<int>(seq->voxels.size()), deepest + 1);
        EXPECT_NEAR(seq->cost, best, 1e-12);
        // The returned path exists and its edges add up to its cost.
        EXPECT_NEAR(path_cost(g.graph, seq->voxels), seq->cost, 1e-12);
      }
    }
  }
}

// The switch layer of a path: the last layer still in C (-1 if it never leaves C).
int switch_of(const RandomGraph& g, const std::vector<int>& p) {
  for (std::size_t i = 0; i + 1 < p.size(); ++i) {
    if (g.set.layers[i].voxels[p[i]].lane == LaneTag::kCurrent &&
        g.set.layers[i + 1].voxels[p[i + 1]].lane != LaneTag::kCurrent) {
      return static_cast<int>(i);
    }
  }
  return -1;
}

TEST(VoxelGraph, EarliestSwitchMatchesBruteForceOnRandomGraphs) {
  // Lane changes: the deepest layer as before, then the earliest switch, then the least cost.
  int differs = 0;  // trials where the rule changes the switch (the test must exercise it)
  for (std::uint64_t seed : {5u, 6u, 11u}) {
    std::mt19937_64 rng(seed);
    for (int trial = 0; trial < 500; ++trial) {
      const RandomGraph g = random_graph(rng);
      std::vector<std::pair<double, std::vector<int>>> paths;
      std::vector<int> path(g.set.layers.size(), -1);
      enumerate(g, 0, 0, 0.0, path, paths);
      const auto plain = search_sequences(g.set, g.graph);
      const auto seqs = search_sequences(g.set, g.graph, true);
      ASSERT_EQ(seqs[0].has_value(), plain[0].has_value());
      if (seqs[0]) {
        EXPECT_EQ(seqs[0]->voxels, plain[0]->voxels);  // lane keeping unchanged
      }
      for (Behavior b : {Behavior::kLeft, Behavior::kRight}) {
        const LaneTag lane = target_lane(b);
        int deepest = -1;
        int earliest = -1;
        double best = std::numeric_limits<double>::infinity();
        for (const auto& [cost, p] : paths) {
          const int depth = static_cast<int>(p.size()) - 1;
          if (g.set.layers[depth].voxels[p.back()].lane != lane) continue;
          const int k = switch_of(g, p);
          if (depth > deepest || (depth == deepest && (k < earliest || (k == earliest && cost < best)))) {
            deepest = depth;
            earliest = k;
            best = cost;
          }
        }
        const auto& seq = seqs[static_cast<int>(b)];
        ASSERT_EQ(seq.has_value(), deepest >= 0) << "seed " << seed << " trial " << trial;
        if (!seq) continue;
        ASSERT_EQ(static_cast<int>(seq->voxels.size()), deepest + 1);
        EXPECT_EQ(seq->switch_layer, earliest) << "seed " << seed << " trial " << trial;
        EXPECT_NEAR(seq->cost, best, 1e-12);
        EXPECT_EQ(switch_of(g, seq->voxels), seq->switch_layer);
        EXPECT_NEAR(path_cost(g.graph, seq->voxels), seq->cost, 1e-12);
        if (plain[static_cast<int>(b)]->switch_layer != seq->switch_layer) ++differs;
      }
    }
  }
  EXPECT_GT(differs, 0);
}

TEST(VoxelGraph, EarliestSwitchTakesTheCostlierEarlyCrossing) {
  // Layers 0-3; C is free (edges cost 0), the left lane is tighter (edges into L cost 0.5).
  // Least cost switches as late as possible (C, C, C, L: cost 0.5); the earliest rule crosses
  // at once (C, L, L, L: cost 1.5).
  RandomGraph g;
  g.set.layers.resize(4);
  for (int i = 0; i < 4; ++i) {
    for (LaneTag lane : {LaneTag::kCurrent, LaneTag::kLeft}) {
      if (i == 0 && lane == LaneTag::kLeft) continue;
      Voxel v;
      v.layer = i;
      v.index = static_cast<int>(g.set.layers[i].voxels.size());
      v.lane = lane;
      g.set.layers[i].voxels.push_back(v);
    }
  }
  g.graph.root = 0;
  g.graph.parents.resize(4);
  g.graph.parents[0].resize(1);
  for (int i = 1; i < 4; ++i) {
    g.graph.parents[i].resize(2);
    g.graph.parents[i][0].push_back({0, 0.0});  // C -> C
    g.graph.parents[i][1].push_back({0, 0.5});  // C -> L
    if (i > 1) g.graph.parents[i][1].push_back({1, 0.5});  // L -> L
  }
  const auto late = search_sequences(g.set, g.graph);
  ASSERT_TRUE(late[1].has_value());
  EXPECT_EQ(late[1]->switch_layer, 2);
  EXPECT_EQ(late[1]->cost, 0.5);
  const auto early = search_sequences(g.set, g.graph, true);
  ASSERT_TRUE(early[1].has_value());
  EXPECT_EQ(early[1]->switch_layer, 0);
  EXPECT_EQ(early[1]->voxels, (std::vector<int>{0, 1, 1, 1}));
  EXPECT_EQ(early[1]->cost, 1.5);
  EXPECT_FALSE(early[2].has_value());
}

TEST(VoxelGraph, SearchIsDeterministicUnderTies) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 100; ++trial) {
    const RandomGraph g = random_graph(rng);
    const auto a = search_sequences(g.set, g.graph);
    const auto b = search_sequences(g.set, g.graph);
    for (int k = 0; k < 3; ++k) {
      ASSERT_EQ(a[k].has_value(), b[k].has_value());
      if (a[k]) {
        EXPECT_EQ(a[k]->voxels, b[k]->voxels);
      }
    }
  }
}

}  // namespace
}  // namespace asvp
