// SUMO network of the track: netconvert output georeferenced like the track, drivable loop.
#include <gtest/gtest.h>
#include <libsumo/libsumo.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <lb/core/error.hpp>
#include <lb/scenarios/track_yaml.hpp>
#include <lb/sim/geo.hpp>
#include <lb/sim/sumo_net.hpp>
#include <regex>
#include <sstream>

namespace fs = std::filesystem;

namespace {

const lb::Track& monza() {
  static const lb::Track t = lb::load_track("monza");
  return t;
}

// A fresh folder per test (tests may run in parallel processes).
std::string temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("lb_sumo_net_test_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

std::string read_file(const std::string& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

struct LaneShape {
  std::string edge;
  int index = 0;
  std::vector<Eigen::Vector2d> points;
};

// The normal (non-internal) lanes of a .net.xml: <lane id="e3_1" index="1" ... shape="x,y ...">.
std::vector<LaneShape> lane_shapes(const std::string& xml) {
  std::vector<LaneShape> out;
  // netconvert writes lanes' attributes in this order (id, index, ..., shape).
  const std::regex lane_re("<lane id=\"([^\":][^\"]*)_([0-9]+)\"[^>]*shape=\"([^\"]+)\"");
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), lane_re);
       it != std::sregex_iterator(); ++it) {
    LaneShape l;
    l.edge = (*it)[1];
    l.index = std::stoi((*it)[2]);
    std::stringstream ss((*it)[3].str());
    std::string xy;
    while (ss >> xy) {
      const size_t c = xy.find(',');
      l.points.emplace_back(std::stod(xy.substr(0, c)), std::stod(xy.substr(c + 1)));
    }
    out.push_back(l);
  }
  return out;
}

}  // namespace

TEST(SumoNet, NetMatchesTrackAndIsReused) {
  const std::string dir = temp_dir("match");
  const lb::Track& t = monza();
  const lb::SumoNet net = lb::build_sumo_net(t, dir);
  ASSERT_TRUE(fs::is_regular_file(net.net_file));
  EXPECT_FALSE(net.reused);
  ASSERT_EQ(net.edge_ids.size(), 12u);
  EXPECT_EQ(net.edge_ids.front(), "e0");
  EXPECT_DOUBLE_EQ(lb::edge_start_s(net, 0), 0.0);
  for (size_t i = 1; i < net.edge_ids.size(); ++i)
    EXPECT_GT(lb::edge_start_s(net, i), lb::edge_start_s(net, i - 1) + 200.0);
  EXPECT_DOUBLE_EQ(net.lap_length_m, t.length_m());
  ASSERT_EQ(net.edge_length_m.size(), 12u);
  EXPECT_NEAR(lb::edge_start_s(net, 11) + net.edge_length_m[11], t.length_m(), 1e-9);
  EXPECT_EQ(lb::sumo_edge_index(net, "e4"), 4);
  EXPECT_EQ(lb::sumo_edge_index(net, ":n4_1"), 4);
  EXPECT_EQ(lb::sumo_edge_index(net, "elsewhere"), -1);
  // The middle lane is the centreline: lane position = s - edge start.
  EXPECT_NEAR(lb::sumo_to_track_s(net, t, "e2", 1, 10.0), lb::edge_start_s(net, 2) + 10.0, 0.05);
  EXPECT_NEAR(lb::sumo_to_track_s(net, t, ":n5_2", 2, 0.05), lb::edge_start_s(net, 5), 1e-9);
  EXPECT_THROW(lb::sumo_to_track_s(net, t, "x9", 0, 1.0), lb::RuntimeError);

  const std::string xml = read_file(net.net_file);
  EXPECT_NE(xml.find("netOffset=\"-521891.245,-5051442.841\""), std::string::npos);
  EXPECT_NE(xml.find("projParameter=\"+proj=utm +zone=32 +ellps=WGS84 +datum=WGS84 +units=m "
                     "+no_defs\""),
            std::string::npos);
  const std::vector<LaneShape> lanes = lane_shapes(xml);
  ASSERT_EQ(lanes.size(), 12u * 3u);
  double worst = 0.0;
  size_t n_points = 0;
  for (const LaneShape& l : lanes) {
    for (const Eigen::Vector2d& p : l.points) {
      const lb::TrackProjection pr = t.project(p);
      worst = std::max(worst, std::abs(pr.lateral_m - t.lane_offset_m(l.index)));
      ++n_points;
    }
  }
  EXPECT_GT(n_points, 3u * 5790u / 2u / 2u);
  EXPECT_LT(worst, 0.1) << "lane centres off their track offsets";

  // Same inputs: the net is found, not rebuilt.
  const auto mtime = fs::last_write_time(net.net_file);
  const lb::SumoNet again = lb::build_sumo_net(t, dir);
  EXPECT_TRUE(again.reused);
  EXPECT_EQ(again.net_file, net.net_file);
  EXPECT_EQ(fs::last_write_time(net.net_file), mtime);
  // Different inputs: a different file.
  lb::SumoNetConfig cfg;
  cfg.edge_count = 8;
  const lb::SumoNet other = lb::build_sumo_net(t, dir, cfg);
  EXPECT_NE(other.net_file, net.net_file);
  EXPECT_EQ(other.edge_ids.size(), 8u);
}

TEST(SumoNet, UnwritableFolderIsARuntimeError) {
  EXPECT_THROW(lb::build_sumo_net(monza(), "/proc/lb_no_such_dir"), lb::RuntimeError);
}

// One libsumo simulation per process: geo conversion and a vehicle driving the whole loop.
TEST(SumoNet, LibsumoGeoreferenceAndLoop) {
  const lb::Track& t = monza();
  const lb::SumoNet net = lb::build_sumo_net(t, temp_dir("libsumo"));
  libsumo::Simulation::start({"sumo", "-n", net.net_file, "--no-step-log", "--no-warnings"});
  const lb::GeoOrigin& o = t.description().origin;
  const double m_lat = 111132.0, m_lon = 111320.0 * std::cos(45.6 * M_PI / 180);
  for (const double s : {0.0, 950.0, 2500.0, 4000.0, 5500.0}) {
    const Eigen::Vector2d p = t.point(s, 2.0);
    const libsumo::TraCIPosition g = libsumo::Simulation::convertGeo(p.x(), p.y());
    const lb::GeoPoint want = lb::local_to_geo(o, {p.x(), p.y(), 0.0});
    EXPECT_LT(std::hypot((g.x - want.lon_deg) * m_lon, (g.y - want.lat_deg) * m_lat), 0.5) << s;
  }
  // A full lap: all edges, then back onto the first.
  std::vector<std::string> route = net.edge_ids;
  route.push_back(net.edge_ids.front());
  libsumo::Route::add("lap", route);
  libsumo::Vehicle::add("car", "lap", "DEFAULT_VEHTYPE", "now", "1", "0", "max");
  std::vector<std::string> visited;
  double worst_lateral = 0.0, worst_ds = 0.0;
  for (int step = 0; step < 2000 && libsumo::Simulation::getMinExpectedNumber() > 0; ++step) {
    libsumo::Simulation::step();
    if (libsumo::Vehicle::getIDCount() == 0) continue;
    const std::string road = libsumo::Vehicle::getRoadID("car");
    if (!road.empty() && road[0] != ':' && (visited.empty() || visited.back() != road))
      visited.push_back(road);
    if (road.empty() || road[0] == ':') continue;
    const libsumo::TraCIPosition p = libsumo::Vehicle::getPosition("car");
    const lb::TrackProjection pr = t.project({p.x, p.y});
    const int lane = libsumo::Vehicle::getLaneIndex("car");
    worst_lateral = std::max(worst_lateral, std::abs(pr.lateral_m - t.lane_offset_m(lane)));
    // SUMO's lane position maps to the track's s: it agrees with projecting x, y.
    const double s =
        lb::sumo_to_track_s(net, t, road, lane, libsumo::Vehicle::getLanePosition("car"));
    const double ds = std::remainder(s - pr.s_m, t.length_m());
    worst_ds = std::max(worst_ds, std::abs(ds));
  }
  libsumo::Simulation::close();
  EXPECT_EQ(visited, route);
  EXPECT_LT(worst_lateral, 0.3);
  EXPECT_LT(worst_ds, 0.5);
}
