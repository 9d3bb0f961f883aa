// SUMO-driven traffic and the runner (libsumo in-process): behaviours reach their goals, the
// paper scenario swaps order exactly twice, runs are deterministic, and a long soak survives.
// Each TEST starts its own simulation(s); ctest runs every TEST in its own process.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <lb/runner/runner.hpp>
#include <lb/scenarios/phases.hpp>
#include <lb/scenarios/scenario_yaml.hpp>
#include <lb/scenarios/track_yaml.hpp>
#include <lb/sim/sumo_net.hpp>
#include <lb/sim/traffic.hpp>
#include <map>
#include <sstream>

#include "test_util.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kScenarios = std::string(LB_SOURCE_DIR) + "/scenarios/";

struct Row {
  double t_s, speed_mps, s_m;
  int lane;
};

// trajectories.csv -> rows per vehicle.
std::map<std::string, std::vector<Row>> read_trajectories(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "t_s,vehicle,x_m,y_m,z_m,yaw_rad,speed_mps,lane,s_m");
  std::map<std::string, std::vector<Row>> out;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string f[9];
    for (auto& x : f) std::getline(ss, x, ',');
    out[f[1]].push_back({std::stod(f[0]), std::stod(f[6]), std::stod(f[8]), std::stoi(f[7])});
  }
  return out;
}

using lb_test::slurp;

lb::RunSummary run(const std::string& scenario, const fs::path& out) {
  fs::remove_all(out);
  lb::RunOptions opt;
  opt.out_dir = out;
  opt.progress = false;
  return lb::run_scenario(lb::load_scenario_file(kScenarios + scenario), opt);
}

fs::path tmp(const std::string& name) {
  return fs::temp_directory_path() / "lb_traffic_test" / name;
}

TEST(Traffic, FollowingHoldsTheTimeGapWithin20Percent) {
  const auto s = run("following.yaml", tmp("following"));
  EXPECT_EQ(s.collisions, 0u);
  const auto traj = read_trajectories(s.out_dir / "trajectories.csv");
  const auto& ego = traj.at("ego");
  const auto& van = traj.at("van");
  ASSERT_EQ(ego.size(), van.size());
  const lb::Track track = lb::load_track("monza");
  int checked = 0;
  for (size_t i = 0; i < ego.size(); ++i) {
    if (ego[i].t_s < 10.0) continue;  // settling
    double d = std::fmod(van[i].s_m - ego[i].s_m + track.length_m(), track.length_m());
    const double gap = d - 0.5 * (2.4 + 5.0);
    const double desired = 1.5 * van[i].speed_mps;
    ASSERT_NEAR(gap, desired, 0.2 * desired) << "t = " << ego[i].t_s;
    ASSERT_EQ(ego[i].lane, van[i].lane);
    ++checked;
  }
  EXPECT_GT(checked, 500);
  // Phases: all following.
  std::ifstream ph(s.out_dir / "phases.csv");
  std::string line;
  std::getline(ph, line);
  EXPECT_EQ(line, "t_s,phase");
  while (std::getline(ph, line)) ASSERT_NE(line.find(",following"), std::string::npos) << line;
}

TEST(Traffic, OvertakeLeftSwapsOrderWithoutCollision) {
  const auto s = run("overtake_left.yaml", tmp("overtake_left"));
  EXPECT_EQ(s.collisions, 0u);
  EXPECT_EQ(s.order_swaps, 1);
  const auto traj = read_trajectories(s.out_dir / "trajectories.csv");
  // The ego used the left lane (1) while passing and ended back in the van's lane, ahead.
  int max_lane = 0;
  for (const Row& r : traj.at("ego")) max_lane = std::max(max_lane, r.lane);
  EXPECT_EQ(max_lane, 1);
  EXPECT_EQ(traj.at("ego").back().lane, traj.at("van").back().lane);
  EXPECT_GT(traj.at("ego").back().s_m, traj.at("van").back().s_m);
}

TEST(Traffic, TargetOvertakesTheEgo) {
  const auto s = run("target_overtakes.yaml", tmp("target_overtakes"));
  EXPECT_EQ(s.collisions, 0u);
  EXPECT_EQ(s.order_swaps, 1);
}

TEST(Traffic, SideBySideIsHeld) {
  const auto s = run("side_by_side.yaml", tmp("side_by_side"));
  EXPECT_EQ(s.collisions, 0u);
  std::ifstream ph(s.out_dir / "phases.csv");
  std::string line;
  std::getline(ph, line);
  int late = 0, beside = 0;
  while (std::getline(ph, line)) {
    if (std::stod(line.substr(0, line.find(','))) < 12.0) continue;  // closing in
    ++late;
    beside += line.find(",side_by_side") != std::string::npos;
  }
  ASSERT_GT(late, 300);
  EXPECT_GT(beside, 0.95 * late);
}

// The paper's run as docs/paper.md rebuilds it (traffic only: no LiDAR, no detectors): two
// swaps, no collision, in line only in the paper's window [100, 130] s (plus the 3 s lane
// change out of it), laterally offset for most of the run, both sides, the ego never faster
// than its 12.5 m/s.
TEST(Traffic, PaperScenarioIsOffsetWithTwoSwapsAndTheInLineWindow) {
  const fs::path out = tmp("paper");
  fs::remove_all(out);
  lb::ScenarioConfig c = lb::load_scenario_file(kScenarios + "monza_serraglio_parabolica.yaml");
  c.lidar_enabled = false;
  c.detectors.clear();
  lb::RunOptions opt;
  opt.out_dir = out;
  opt.progress = false;
  const auto s = lb::run_scenario(c, opt);
  EXPECT_EQ(s.collisions, 0u);
  EXPECT_EQ(s.order_swaps, 2);
  std::ifstream ph(out / "phases.csv");
  std::string line;
  std::getline(ph, line);
  std::map<std::string, int> count;
  double first_inline = 1e9, last_inline = -1;
  int rows = 0;
  while (std::getline(ph, line)) {
    const double t = std::stod(line.substr(0, line.find(',')));
    const std::string p = line.substr(line.find(',') + 1);
    ++count[p];
    ++rows;
    if (p == "following") first_inline = std::min(first_inline, t);
    if (p == "following") last_inline = std::max(last_inline, t);
  }
  EXPECT_GE(first_inline, 100.0);
  EXPECT_LE(last_inline, 133.0);
  EXPECT_GT(count["following"], 20 * 26);  // most of the window, at 20 ticks a second
  EXPECT_EQ(count["leading"], 0);
  for (const char* p : {"offset_following", "offset_leading", "overtaking", "side_by_side"})
    EXPECT_GT(count[p], 0) << p;
  EXPECT_GT(count["offset_following"] + count["offset_leading"], 0.6 * rows);
  const auto traj = read_trajectories(out / "trajectories.csv");
  EXPECT_NEAR(traj.at("ego").front().s_m, 2907, 5);
  EXPECT_GT(traj.at("ego").back().s_m, 5500);  // past the Parabolica exit (s = 5545)
  int van_left = 0, van_right = 0;
  for (std::size_t i = 0; i < traj.at("ego").size(); ++i) {
    EXPECT_LE(traj.at("ego")[i].speed_mps, 12.5 + 1e-6);
    const int d = traj.at("van")[i].lane - traj.at("ego")[i].lane;
    van_left += d > 0;
    van_right += d < 0;
  }
  EXPECT_GT(van_left, 0);
  EXPECT_GT(van_right, 0);
}

TEST(Traffic, SameSeedGivesByteIdenticalTrajectories) {
  const auto a = run("overtake_left.yaml", tmp("det_a"));
  const auto b = run("overtake_left.yaml", tmp("det_b"));
  const std::string ta = slurp(a.out_dir / "trajectories.csv");
  EXPECT_FALSE(ta.empty());
  EXPECT_EQ(ta, slurp(b.out_dir / "trajectories.csv"));
  EXPECT_EQ(slurp(a.out_dir / "phases.csv"), slurp(b.out_dir / "phases.csv"));
}

TEST(Traffic, RunFolderIsCompleteAndLeavesNoTemporaries) {
  const auto s = run("following.yaml", tmp("folder"));
  EXPECT_NE(slurp(s.out_dir / "run.json").find("\"status\": \"complete\""), std::string::npos);
  for (const auto& e : fs::directory_iterator(s.out_dir))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
}

// Soak: two vehicles lapping Monza (following and overtaking each other over and over) for
// 20,000 simulated seconds: routes are extended every lap and SUMO must never crash.
TEST(Traffic, Soak20000SimulatedSeconds) {
  const lb::Track track = lb::load_track("monza");
  const lb::SumoNet net = lb::build_sumo_net(track, tmp("soak_net").string());
  lb::TrafficConfig cfg;
  cfg.step_s = 0.1;
  lb::VehicleSpec ego{"ego", lb::quadricycle_type(), 100.0, 0, 15.0, {}};
  lb::VehicleSpec van{"van", lb::van_type(), 140.0, 0, 15.0, {}};
  lb::BehaviourStep follow, overtake, cruise;
  follow.kind = lb::BehaviourKind::kFollow;
  follow.target = "van";
  cruise.speed_mps = 18.0;
  van.timeline = {cruise};
  ego.timeline = {follow};
  lb::Traffic traffic(track, {net.net_file, net.edge_ids, net.edge_start_s_m}, cfg, {ego, van});
  double travelled_m = 0.0, last_s = traffic.states()[0].s_m;
  while (traffic.time_s() < 20000.0) {
    traffic.step();
    const double s = traffic.states()[0].s_m;
    travelled_m += std::fmod(s - last_s + track.length_m(), track.length_m());
    last_s = s;
  }
  EXPECT_TRUE(traffic.collisions().empty());
  EXPECT_GT(travelled_m / track.length_m(), 30.0);  // dozens of laps, each a route extension
}

}  // namespace
