// SUMO network of the track through netconvert's plain XML input (nodes + edges).
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>

#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <lb/core/atomic_file.hpp>
#include <lb/core/error.hpp>
#include <lb/core/read_file.hpp>
#include <lb/sim/sumo_net.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace lb {
namespace {

// netconvert options; part of the input hash. Straight continuation nodes with short,
// straight internal lanes: no corner detail, no turnarounds, internal links kept so vehicles
// cross the nodes; the net keeps the input coordinates (no normalisation to the bounding box),
// written to 1 mm so that netOffset is the origin exactly.
const char* const kNetconvertOptions =
    " --offset.disable-normalization true --no-turnarounds true --no-internal-links false"
    " --junctions.corner-detail 0 --junctions.limit-turn-speed -1 --no-warnings true"
    " --precision 3";

std::uint64_t fnv1a(const std::string& s, std::uint64_t h = 14695981039346656037ull) {
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  return h;
}

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", v);
  return buf;
}

// Edge boundaries: evenly spaced, each (but s = 0) moved to the straightest spot nearby so
// that nodes lie where the road barely turns.
std::vector<double> split_points(const Track& t, int n) {
  std::vector<double> s_split{0.0};
  const double L = t.length_m(), span = L / n / 3.0;
  for (int k = 1; k < n; ++k) {
    const double target = L * k / n;
    double best = target, best_k = std::abs(t.at(target).curvature_1pm);
    for (double s = target - span; s <= target + span; s += 2.0) {
      const double kappa = std::abs(t.at(s).curvature_1pm);
      if (kappa < best_k) best = s, best_k = kappa;
    }
    s_split.push_back(best);
  }
  return s_split;
}

std::string location_xml(const Track& t) {
  const GeoOrigin& o = t.description().origin;
  Eigen::Vector2d lo = t.at(0).position, hi = lo;
  for (const TrackSample& c : t.sample(2.0)) {
    lo = lo.cwiseMin(c.position);
    hi = hi.cwiseMax(c.position);
  }
  const Eigen::Vector2d off(o.easting_m, o.northing_m);
  std::ostringstream x;
  x << "  <location netOffset=\"" << fmt(-o.easting_m) << "," << fmt(-o.northing_m)
    << "\" convBoundary=\"" << fmt(lo.x()) << "," << fmt(lo.y()) << "," << fmt(hi.x()) << ","
    << fmt(hi.y()) << "\" origBoundary=\"" << fmt(lo.x() + off.x()) << "," << fmt(lo.y() + off.y())
    << "," << fmt(hi.x() + off.x()) << "," << fmt(hi.y() + off.y())
    << "\" projParameter=\"+proj=utm +zone=" << o.utm_zone << (o.northern ? "" : " +south")
    << " +ellps=WGS84 +datum=WGS84 +units=m +no_defs\"/>\n";
  return x.str();
}

struct PlainXml {
  std::string nodes, edges;
};

PlainXml plain_xml(const Track& t, const std::vector<double>& s_split, const SumoNetConfig& cfg,
                   std::vector<std::string>* edge_ids, std::vector<double>* edge_lengths) {
  const TrackDescription& d = t.description();
  const size_t n = s_split.size();
  std::ostringstream nod, edg;
  nod << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<nodes version=\"1.6\">\n" << location_xml(t);
  edg << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<edges version=\"1.6\">\n";
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d p = t.at(s_split[i]).position;
    nod << "  <node id=\"n" << i << "\" x=\"" << fmt(p.x()) << "\" y=\"" << fmt(p.y())
        << "\" type=\"priority\"/>\n";
    const double s0 = s_split[i], s1 = i + 1 < n ? s_split[i + 1] : t.length_m();
    const int m = std::max(1, static_cast<int>(std::ceil((s1 - s0) / cfg.shape_step_m)));
    std::string shape;
    for (int j = 0; j <= m; ++j) {
      const Eigen::Vector2d q = t.at(s0 + (s1 - s0) * j / m).position;
      shape += (j ? " " : "") + fmt(q.x()) + "," + fmt(q.y());
    }
    const std::string id = "e" + std::to_string(i);
    edge_ids->push_back(id);
    edge_lengths->push_back(s1 - s0);
    edg << "  <edge id=\"" << id << "\" from=\"n" << i << "\" to=\"n" << (i + 1) % n
        << "\" priority=\"1\" numLanes=\"" << d.lane_count << "\" speed=\""
        << fmt(cfg.speed_limit_mps) << "\" width=\"" << fmt(d.lane_width_m) << "\" length=\""
        << fmt(s1 - s0) << "\" spreadType=\"center\" shape=\"" << shape << "\"/>\n";
  }
  nod << "</nodes>\n";
  edg << "</edges>\n";
  return {nod.str(), edg.str()};
}

std::string read_tail(const fs::path& p, size_t max_chars) {
  const std::string s = read_file_if_present(p).value_or("");
  return s.size() > max_chars ? s.substr(s.size() - max_chars) : s;
}

// fork/exec, not std::system: system() ignores SIGINT and SIGTERM in the caller while the
// child runs, so a Ctrl-C during netconvert was lost and the run went on (issue 26).
int spawn_and_wait(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) throw RuntimeError("netconvert: fork failed");
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      ::dup2(fd, STDOUT_FILENO);
      ::dup2(fd, STDERR_FILENO);
      ::close(fd);
    }
    ::execv(argv[0], argv.data());
    ::_exit(127);  // as the shell reports a missing command
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw RuntimeError("netconvert: waitpid failed");
  return status;
}

void run_netconvert(const fs::path& nod, const fs::path& edg, const fs::path& net) {
  // Per-process temporaries: two processes may build the same net at once.
  const std::string pid = std::to_string(::getpid());
  const fs::path tmp = net.string() + ".tmp" + pid + ".xml", log = net.string() + ".log" + pid;
  std::vector<std::string> args = {LB_NETCONVERT, "--node-files=" + nod.string(),
                                   "--edge-files=" + edg.string(), "-o", tmp.string()};
  std::istringstream options(kNetconvertOptions);
  for (std::string o; options >> o;) args.push_back(o);
  const int status = spawn_and_wait(args, log);
  if (WIFSIGNALED(status) && (WTERMSIG(status) == SIGINT || WTERMSIG(status) == SIGTERM)) {
    std::error_code ec;
    fs::remove(tmp, ec);
    fs::remove(log, ec);
    throw InterruptedError("interrupted while netconvert built the SUMO net");
  }
  if (status != 0 || !fs::is_regular_file(tmp)) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw RuntimeError("netconvert failed (status " + std::to_string(status) +
                       "): " + read_tail(log, 600));
  }
  fs::rename(tmp, net);  // atomic: a reader sees the whole net or none
  std::error_code ec;
  fs::remove(log, ec);
}

}  // namespace

SumoNet build_sumo_net(const Track& track, const std::string& out_dir, const SumoNetConfig& cfg) {
  if (cfg.edge_count < 2) throw RuntimeError("build_sumo_net: edge_count must be at least 2");
  SumoNet net;
  net.lap_length_m = track.length_m();
  net.edge_start_s_m = split_points(track, cfg.edge_count);
  const PlainXml xml = plain_xml(track, net.edge_start_s_m, cfg, &net.edge_ids, &net.edge_length_m);
  char hash[17];
  std::snprintf(hash, sizeof hash, "%016" PRIx64,
                fnv1a(kNetconvertOptions, fnv1a(xml.edges, fnv1a(xml.nodes))));
  const std::string name = track.description().name.empty() ? "track" : track.description().name;
  const fs::path dir(out_dir), stem = dir / (name + "_" + hash);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw RuntimeError("cannot create " + out_dir + ": " + ec.message());
  const fs::path net_path = stem.string() + ".net.xml";
  net.net_file = net_path.string();
  if (fs::is_regular_file(net_path)) {
    net.reused = true;
    return net;
  }
  const fs::path nod = stem.string() + ".nod.xml", edg = stem.string() + ".edg.xml";
  write_file_atomic(nod, xml.nodes);
  write_file_atomic(edg, xml.edges);
  run_netconvert(nod, edg, net_path);
  return net;
}

double edge_start_s(const SumoNet& net, size_t i) { return net.edge_start_s_m.at(i); }

int sumo_edge_index(const SumoNet& net, const std::string& road_id) {
  if (road_id.size() > 2 && road_id[0] == ':' && road_id[1] == 'n') {
    // Internal edge ":n<i>_<k>" of node i, where edge i starts.
    const size_t end = road_id.find('_');
    try {
      const int i = std::stoi(road_id.substr(2, end - 2));
      return i >= 0 && static_cast<size_t>(i) < net.edge_ids.size() ? i : -1;
    } catch (const std::exception&) {
      return -1;
    }
  }
  for (size_t i = 0; i < net.edge_ids.size(); ++i)
    if (net.edge_ids[i] == road_id) return static_cast<int>(i);
  return -1;
}

double sumo_to_track_s(const SumoNet& net, const Track& track, const std::string& road_id,
                       int lane_index, double lane_pos_m) {
  const int i = sumo_edge_index(net, road_id);
  if (i < 0) throw RuntimeError("not an edge of the track's SUMO net: '" + road_id + "'");
  const double s0 = edge_start_s(net, i), len = net.edge_length_m.at(i);
  if (road_id[0] == ':') return s0;
  // The lane's shape: the centreline offset by the lane's lateral, sampled like the edge shape.
  const double lat = track.lane_offset_m(lane_index);
  const int m = std::max(1, static_cast<int>(std::ceil(len / 2.0)));
  std::vector<double> g(m + 1, 0.0);
  Eigen::Vector2d prev = track.point(s0, lat);
  for (int j = 1; j <= m; ++j) {
    const Eigen::Vector2d p = track.point(s0 + len * j / m, lat);
    g[j] = g[j - 1] + (p - prev).norm();
    prev = p;
  }
  const double target = std::clamp(lane_pos_m, 0.0, len) * g[m] / len;
  const size_t j = std::min<size_t>(m, std::upper_bound(g.begin(), g.end(), target) - g.begin());
  const double f = j == 0 ? 0.0 : (target - g[j - 1]) / std::max(1e-12, g[j] - g[j - 1]);
  const double s = s0 + len * ((j == 0 ? 0.0 : j - 1.0) + f) / m;
  return wrap_s(s, net.lap_length_m);
}

}  // namespace lb
