#pragma once
// A SUMO road network of the track: the centreline split into a loop of edges, built with
// netconvert so that SUMO's net coordinates equal the track's local frame and its <location>
// georeferences them like the track (UTM, netOffset = -origin).
#include <lb/sim/track.hpp>
#include <string>
#include <vector>

namespace lb {

struct SumoNetConfig {
  int edge_count = 12;            // edges around the loop (>= 2)
  double shape_step_m = 2.0;      // centreline sampling of each edge's shape [m]
  double speed_limit_mps = 25.0;  // lane speed limit [m/s] (90 km/h)
};

struct SumoNet {
  std::string net_file;                // the .net.xml
  std::vector<std::string> edge_ids;   // in driving order; edge i starts at edge_start_s_m[i]
  std::vector<double> edge_start_s_m;  // track arc length where each edge starts [m]
  std::vector<double> edge_length_m;   // track arc length of each edge = its SUMO length [m]
  double lap_length_m = 0.0;
  bool reused = false;  // true when an up-to-date net was found and netconvert did not run
};

// Writes <out_dir>/<track>_<hash>.{nod,edg}.xml and runs netconvert (LB_NETCONVERT) into
// <out_dir>/<track>_<hash>.net.xml, unless that file already exists: the hash covers every
// input (the XML and the netconvert options), so an existing file is up to date.
// Throws RuntimeError when out_dir is unwritable or netconvert fails (with its log).
SumoNet build_sumo_net(const Track& track, const std::string& out_dir,
                       const SumoNetConfig& cfg = {});

// Track arc length where edge i starts [m].
double edge_start_s(const SumoNet& net, size_t i);
// Index of a SUMO road id ("e3", or ":n3_0", the internal edge of node 3 where edge 3 starts);
// -1 when it is not part of the net.
int sumo_edge_index(const SumoNet& net, const std::string& road_id);
// Track s of a libsumo (Vehicle::getRoadID, getLaneIndex, getLanePosition). Each edge's SUMO
// length is its centreline arc length and SUMO stretches every lane's shape uniformly to it,
// so on the middle of the road s = edge start + lane position, while an outer lane in a curve
// runs ahead / behind; this undoes that stretch along the lane's own shape (within ~0.1 m).
// On a node's internal lane (0.1 m long) s is the start of the next edge. RuntimeError for a
// road id that is not in the net.
double sumo_to_track_s(const SumoNet& net, const Track& track, const std::string& road_id,
                       int lane_index, double lane_pos_m);

}  // namespace lb
