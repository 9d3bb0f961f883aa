#include <algorithm>
#include <array>
#include <cmath>
#include <lb/core/error.hpp>
#include <lb/sensors/vlp16_pcap.hpp>

namespace lb {

std::uint8_t vlp16_mode_byte(ReturnMode m) {
  switch (m) {
    case ReturnMode::kLast:
      return kVlp16ModeLast;
    case ReturnMode::kDual:
      return kVlp16ModeDual;
    default:
      return kVlp16ModeStrongest;
  }
}

std::optional<ReturnMode> vlp16_mode_from_byte(std::uint8_t b) {
  switch (b) {
    case kVlp16ModeStrongest:
      return ReturnMode::kStrongest;
    case kVlp16ModeLast:
      return ReturnMode::kLast;
    case kVlp16ModeDual:
      return ReturnMode::kDual;
    default:
      return std::nullopt;
  }
}

// One firing sequence as the packet carries it: [0] strongest (or only), [1] last return.
struct Vlp16PcapWriter::Sequence {
  double t_s = 0.0;  // simulation time of the sequence's first firing [s]
  std::uint16_t azimuth_cdeg = 0;
  std::array<std::array<std::uint16_t, 32>, 2> distance{};
  std::array<std::array<std::uint8_t, 32>, 2> reflectivity{};
};

namespace {

int sequences_per_block(const LidarSpec& s) { return kVlp16Channels / s.laser_count(); }

std::uint16_t azimuth_cdeg(double spin_deg) {
  long long a = std::llround(spin_deg * 100.0) % 36000;
  if (a < 0) a += 36000;
  return static_cast<std::uint16_t>(a);
}

}  // namespace

Vlp16PcapWriter::Vlp16PcapWriter(const std::filesystem::path& path, const LidarConfig& config,
                                 double epoch_unix_s)
    : config_(config), epoch_unix_s_(epoch_unix_s), pcap_(path) {
  const LidarSpec& s = config_.spec;
  if (s.packet_product_id == 0 || s.laser_count() == 0 || s.laser_count() > kVlp16Channels ||
      kVlp16Channels % s.laser_count() != 0)
    throw ConfigError("lidar config", 0, "model",
                      "the " + s.name + " has no Velodyne 12-block packet format");
}

Vlp16PcapWriter::~Vlp16PcapWriter() = default;

void Vlp16PcapWriter::write_frame(const LidarFrame& frame) {
  if (closed_) throw RuntimeError("vlp16 pcap: write_frame after close");
  const LidarSpec& spec = config_.spec;
  const FiringGrid g = firing_grid(config_, frame.t_start_s);
  const std::vector<double> dt = laser_firing_offsets_s(spec);
  std::vector<Sequence> seqs(static_cast<size_t>(std::max(0LL, g.end - g.first)));
  for (size_t k = 0; k < seqs.size(); ++k) {
    seqs[k].t_s = double(g.first + (long long)k) * g.period_s;
    seqs[k].azimuth_cdeg =
        azimuth_cdeg(360.0 * config_.rotation_hz * (seqs[k].t_s - frame.t_start_s));
  }
  const double t0_rel = double(g.first) * g.period_s - frame.t_start_s;
  const std::vector<int> laser_of_ring = lasers_of_rings(spec);
  for (const LidarPoint& p : frame.points) {
    if (p.ring >= spec.lasers.size()) continue;
    // Packets hold channels by laser id; points number rings by elevation.
    const int laser = laser_of_ring[p.ring];
    const long long k = std::llround((p.time_s - dt[laser] - t0_rel) / g.period_s);
    if (k < 0 || k >= (long long)seqs.size()) continue;
    const double dz = p.z - spec.lasers[laser].vertical_offset_m;
    const double r = std::sqrt(double(p.x) * p.x + double(p.y) * p.y + dz * dz);
    const int which = p.return_index ? 1 : 0;
    seqs[k].distance[which][laser] =
        static_cast<std::uint16_t>(std::clamp(std::llround(r / kVlp16DistanceUnitM), 1LL, 65535LL));
    seqs[k].reflectivity[which][laser] =
        static_cast<std::uint8_t>(std::clamp(std::lround(p.intensity), 0L, 255L));
  }
  for (Sequence& s : seqs) {
    for (int i = 0; i < spec.laser_count(); ++i)
      if (s.distance[1][i] == 0) {  // one echo: the last return is the strongest one
        s.distance[1][i] = s.distance[0][i];
        s.reflectivity[1][i] = s.reflectivity[0][i];
      }
    push(s);
  }
}

void Vlp16PcapWriter::push(const Sequence& s) {
  pending_.push_back(s);
  const int per_block = sequences_per_block(config_.spec);
  const int per_packet = (config_.return_mode == ReturnMode::kDual ? 6 : 12) * per_block;
  if (int(pending_.size()) == per_packet) emit_packet();
}

void Vlp16PcapWriter::emit_packet() {
  const LidarSpec& spec = config_.spec;
  const int n = spec.laser_count(), per_block = sequences_per_block(spec);
  const bool dual = config_.return_mode == ReturnMode::kDual;
  Vlp16Packet pk;
  pk.mode_byte = vlp16_mode_byte(config_.return_mode);
  pk.product_id = static_cast<std::uint8_t>(spec.packet_product_id);
  const double t_first = epoch_unix_s_ + pending_.front().t_s;
  pk.timestamp_us = static_cast<std::uint32_t>(std::llround(std::fmod(t_first, 3600.0) * 1e6));
  for (int b = 0; b < kVlp16Blocks; ++b) {
    // Dual (VLP-16 manual 9.3.2.2): block pairs of the same firings, last return first.
    const int first_seq = (dual ? b / 2 : b) * per_block;
    const int which = dual && b % 2 == 0 ? 1 : 0;
    Vlp16Block& blk = pk.blocks[b];
    blk.azimuth_cdeg = pending_[first_seq].azimuth_cdeg;
    for (int j = 0; j < per_block; ++j)
      for (int laser = 0; laser < n; ++laser) {
        blk.distance[j * n + laser] = pending_[first_seq + j].distance[which][laser];
        blk.reflectivity[j * n + laser] = pending_[first_seq + j].reflectivity[which][laser];
      }
  }
  std::uint8_t payload[kVlp16PayloadBytes];
  encode_vlp16(pk, payload);
  const auto frame = make_udp_frame(payload, sizeof payload, kVlp16DataPort, kVlp16DataPort);
  // Sent once its last firing is done.
  const double period = spec.sequence_period_at(config_.rotation_hz);
  pcap_.write(t_first + double(pending_.size()) * period, frame.data(), frame.size());
  ++packets_;
  pending_.clear();
}

void Vlp16PcapWriter::close() {
  if (closed_) return;
  if (!pending_.empty()) {
    const double period = config_.spec.sequence_period_at(config_.rotation_hz);
    const double step_deg = 360.0 * config_.rotation_hz * period;
    while (!pending_.empty()) {  // pad with firings that saw nothing
      Sequence s;
      s.t_s = pending_.back().t_s + period;
      s.azimuth_cdeg = azimuth_cdeg(pending_.back().azimuth_cdeg / 100.0 + step_deg);
      push(s);
    }
  }
  pcap_.commit();
  closed_ = true;
}

}  // namespace lb
