#!/usr/bin/env python3
"""Writes the seed corpora under fuzz/corpus/<target>/ (small valid and near-valid inputs).

Run from anywhere: python3 fuzz/make_corpus.py. The files are committed; rerun only to change
them. Each seed is a few hundred bytes to a few KB so that libFuzzer's default -max_len (the
largest seed) stays small.
"""
import math
import os
import struct

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "corpus")


def put(target, name, data):
    d = os.path.join(ROOT, target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data.encode() if isinstance(data, str) else data)


# --- YAML -----------------------------------------------------------------------------------
SCENARIO = """name: seed
track: monza
start: {section: Serraglio}
duration_s: 2
step_s: 0.05
seed: 7
ego: ego
target: van
vehicles:
  - name: ego
    type: quadricycle
    start: {offset_m: 0, lane: 0, speed_mps: 14}
    behaviours:
      - {at: {t_s: 0}, do: follow, target: van, time_gap_s: 1.5}
  - name: van
    type: van
    start: {offset_m: 30, lane: 0, speed_mps: 14}
    gnss: {rate_hz: 10, initial_state: rtk_fixed}
sensors:
  lidar: {model: vlp16, rotation_hz: 10, return_mode: strongest}
detectors: [geometric]
"""
put("scenario_yaml", "full.yaml", SCENARIO)
put("scenario_yaml", "minimal.yaml",
    "name: m\ntrack: monza\nstart: {section: Serraglio}\nduration_s: 1\nego: ego\ntarget: ego\n"
    "vehicles:\n  - {name: ego, type: quadricycle}\n")
put("scenario_yaml", "assertions.yaml", SCENARIO +
    "assertions:\n  - {detector: geometric, metric: availability, gt: exact, min: 0.5}\n")


def circle_track(n, radius_m):
    # Clockwise: the angle decreases along the polyline.
    pts = []
    for i in range(n):
        a = -2 * math.pi * i / n
        pts.append("  - [%.1f, %.1f]" % (radius_m * math.cos(a), radius_m * math.sin(a)))
    return pts


lap = 2 * math.pi * 100
TRACK = "\n".join([
    "name: ring", "direction: clockwise", "lane_count: 2", "lane_width_m: 3.5",
    "verge_left_m: 1.0", "verge_right_m: 1.0", "runoff_left_m: 5.0", "runoff_right_m: 5.0",
    "barrier_offset_m: 2.0", "origin:", "  utm_zone: 32", "  northern: true",
    "  easting_m: 500000.0", "  northing_m: 5000000.0", "sections:",
    "  - {name: \"North\", s_from_m: 10, s_to_m: %d}" % int(lap / 3),
    "  - {name: South, s_from_m: %d, s_to_m: %d}" % (int(lap / 2), int(lap - 10)),
    "polyline:"] + circle_track(12, 100.0)) + "\n"
put("track_yaml", "ring.yaml", TRACK)

SPEC = """name: tiny4
elevation_deg: [-3, -1, 1, 3]
vertical_offset_m: [0.001, 0.0, 0.0, -0.001]
lasers_per_firing: 1
firing_period_s: 2.304e-6
sequence_period_s: 55.296e-6
rotation_hz: {default: 10, min: 5, max: 20}
clockwise: true
min_range_m: 0.5
max_range_m: 100.0
range_resolution_m: 0.002
range_noise_sigma_m: 0.015
beam_divergence_rad: 0.003
wavelength_nm: 903
return_modes: [strongest, last, dual]
packet_product_id: 0x22
"""
put("lidar_spec_yaml", "tiny4.yaml", SPEC)
put("lidar_spec_yaml", "no_optional.yaml", "\n".join(
    l for l in SPEC.splitlines() if not l.startswith(("wavelength", "packet", "return"))) + "\n")
# Near-valid (issue 26): each timing field in range, together over the ray budget.
put("lidar_spec_yaml", "ray_budget.yaml", SPEC.replace("sequence_period_s:", "sequences_per_revolution: 1000000\n#"))


# --- pcap -----------------------------------------------------------------------------------
def vlp16_payload(az0_cdeg, mode=0x37, product=0x22, t_us=1000):
    out = bytearray()
    for b in range(12):
        out += b"\xff\xee" + struct.pack("<H", (az0_cdeg + 20 * b) % 36000)
        for c in range(32):
            out += struct.pack("<HB", 0 if c % 5 == 4 else 2500 + 37 * c, (7 * c) % 256)
    out += struct.pack("<I", t_us) + bytes([mode, product])
    assert len(out) == 1206
    return bytes(out)


def udp_frame(payload, dst_port=2368):
    ip = bytearray(20)
    ip[0] = 0x45
    ip[2:4] = struct.pack(">H", 28 + len(payload))
    ip[6:8] = struct.pack(">H", 0x4000)
    ip[8], ip[9] = 64, 17
    ip[12:16] = bytes([192, 168, 1, 201])
    ip[16:20] = b"\xff\xff\xff\xff"
    udp = struct.pack(">HHHH", 2368, dst_port, 8 + len(payload), 0)
    return b"\xff" * 6 + bytes([0x60, 0x76, 0x88, 0, 0, 1]) + b"\x08\x00" + bytes(ip) + udp + payload


def pcap(frames, nanoseconds=False, big_endian=False):
    e = ">" if big_endian else "<"
    magic = 0xA1B23C4D if nanoseconds else 0xA1B2C3D4
    out = struct.pack(e + "IHHiIII", magic, 2, 4, 0, 0, 65535, 1)
    for i, f in enumerate(frames):
        out += struct.pack(e + "IIII", 1700000000, 1327 * i, len(f), len(f)) + f
    return out


# Three packets whose azimuth wraps after the second: one full revolution boundary.
pk = [udp_frame(vlp16_payload(a, t_us=1000 + 1327 * i)) for i, a in enumerate([35500, 35740, 100])]
put("pcap", "wrap.pcap", pcap(pk))
put("pcap", "dual_be.pcap", pcap([udp_frame(vlp16_payload(35800, mode=0x39)),
                                  udp_frame(vlp16_payload(200, mode=0x39))], big_endian=True))
position = bytearray(512)
position[206:206 + 20] = b"$GPRMC,120000,A,4537"
put("pcap", "position_ns.pcap", pcap([udp_frame(bytes(position), 8308), pk[0]], nanoseconds=True))
put("pcap", "empty.pcap", pcap([]))
# Issue 26: an azimuth of 65535 (no sensor reports it): the packet is skipped with a warning.
bad_az = bytearray(vlp16_payload(0))
bad_az[2:4] = b"\xff\xff"
put("pcap", "azimuth_65535.pcap", pcap([udp_frame(bytes(bad_az))]))

# --- PCD ------------------------------------------------------------------------------------
pts = [(1.0 + i, -0.5 * i, 0.1 * i, 10.0 * i, i % 16, 0.001 * i) for i in range(6)]
hdr = ("# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\n"
       "FIELDS x y z intensity ring time\nSIZE 4 4 4 4 2 4\nTYPE F F F F U F\n"
       "COUNT 1 1 1 1 1 1\nWIDTH %d\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS %d\n" % (
           len(pts), len(pts)))
put("pcd", "binary.pcd", (hdr + "DATA binary\n").encode() +
    b"".join(struct.pack("<ffffHf", *p) for p in pts))
put("pcd", "ascii.pcd", hdr + "DATA ascii\n" + "".join("%g %g %g %g %d %g\n" % p for p in pts))


def lzf_literals(data):
    """LZF as literal runs only (a control byte n - 1, then n <= 32 bytes): valid, no gain."""
    out = bytearray()
    for i in range(0, len(data), 32):
        run = data[i:i + 32]
        out += bytes([len(run) - 1]) + run
    return bytes(out)


# binary_compressed: the fields one after another (x of every point, then y, ...), LZF'd, after
# two uint32: the compressed and the uncompressed size. Issue 26: a huge uncompressed claim.
xyz_hdr = ("VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 4\nHEIGHT 1\n"
           "POINTS 4\nDATA binary_compressed\n")
soa = b"".join(struct.pack("<4f", *[p[k] for p in pts[:4]]) for k in range(3))
packed = lzf_literals(soa)
put("pcd", "compressed.pcd", xyz_hdr.encode() + struct.pack("<II", len(packed), len(soa)) + packed)
put("pcd", "compressed_claims_4g.pcd",
    xyz_hdr.encode() + struct.pack("<II", len(packed), 0xFFFFFFF0) + packed)
put("pcd", "xyz_only.pcd", "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
    "WIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n1 2 3\n4 5 6\n")
# Shapes of the PCL 1.13 crashes pcd_fuzz found (docs/reliability.md), refused now: a header
# line after DATA (PCL's header loop goes on) and a line of blanks in the header (it ends there).
put("pcd", "header_line_after_data.pcd", "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n"
    "COUNT 1 1 1\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\nSIZE 4 4 5\n1 2 3\n")
put("pcd", "blank_line_in_header.pcd", "\n\r\n# c\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\n"
    "TYPE F F F\nCOUNT 1 1 1\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n")

# --- KITTI ----------------------------------------------------------------------------------
put("kitti_bin", "unit.bin", b"".join(struct.pack("<ffff", 5 + i, i, -1.5, 0.1 * i) for i in range(8)))
put("kitti_bin", "scale255.bin", b"".join(struct.pack("<ffff", 3, -i, 0.5, 40.0 * i) for i in range(6)))
put("kitti_bin", "empty.bin", b"")
put("kitti_text", "label.txt",
    "Car 0.00 0 -1.58 587.0 173.3 614.1 200.1 1.65 1.67 3.64 -0.65 1.71 46.70 -1.59\n"
    "Van 0.00 0 1.99 100.0 150.0 200.0 250.0 2.20 1.90 4.80 3.10 1.60 12.30 1.85 0.93\n"
    "DontCare -1 -1 -10 503.89 169.71 590.61 190.13 -1 -1 -1 -1000 -1000 -1000 -10\n")
put("kitti_text", "calib.txt",
    "P0: 7.07e+02 0 6.04e+02 0 0 7.07e+02 1.80e+02 0 0 0 1 0\n"
    "R0_rect: 0.9999 0.0098 -0.0074 -0.0098 0.9999 -0.0043 0.0074 0.0042 0.9999\n"
    "Tr_velo_to_cam: 0.0002 -0.9999 -0.0106 -0.0051 0.0104 0.0106 -0.9998 -0.0793 "
    "0.9999 0.0001 0.0105 -0.2721\n")

# --- study YAML (label fuzz/corpus/study_yaml/fuzz.yaml: base paths relative to it) -----------
put("study_yaml", "axes.yaml",
    "name: seed\nbase: ../scenario_yaml/minimal.yaml\noverrides:\n  duration_s: 1\n"
    "axes:\n  seed: [1, 2]\n  duration_s: {from: 1, to: 2, step: 0.5}\n"
    "metrics:\n  - exact.availability\n")
put("study_yaml", "override_only.yaml",
    "base: ../scenario_yaml/full.yaml\noverrides:\n  detectors: [geometric]\n"
    "axes:\n  vehicles.van.start.speed_mps: [10, 12]\n")

# --- detections (KITTI layout in the LiDAR frame; CSV) ----------------------------------------
put("detections", "kitti.txt",
    "Car 0 0 0 0 0 0 0 1.6 1.8 4.2 12.5 -0.3 -1.7 0.05 0.9\n"
    "Van 0 0 0 0 0 0 0 2.2 2.0 5.0 30.0 3.5 -1.6 nan\n")
put("detections", "detections.csv",
    "frame,id,x_m,y_m,z_m,length_m,width_m,height_m,yaw_rad,class,confidence\n"
    "0,1,12.5,-0.3,-0.9,4.2,1.8,1.6,0.05,small_motor,0.9\n"
    "1,1,12.0,-0.2,-0.9,4.2,1.8,1.6,,big_motor,\n")

# --- mcap (a ROS 2 bag: one PointCloud2 channel; https://mcap.dev/spec) -----------------------
import zlib  # noqa: E402  (CRC-32 as the spec's)


class Cdr:
    """XCDR1 little-endian: 00 01 00 00, primitives aligned to their size after the header."""

    def __init__(self):
        self.b = bytearray()

    def put(self, fmt, v):
        n = struct.calcsize("<" + fmt)
        self.b += b"\0" * (-len(self.b) % n)
        self.b += struct.pack("<" + fmt, v)

    def string(self, s):
        self.put("I", len(s) + 1)
        self.b += s.encode() + b"\0"

    def data(self):
        return b"\x00\x01\x00\x00" + bytes(self.b)


def point_cloud2(points, sec=1, frame="velodyne_top"):
    c = Cdr()
    c.put("i", sec)
    c.put("I", 0)
    c.string(frame)
    c.put("I", 1)
    c.put("I", len(points))
    fields = [("x", 0, 7), ("y", 4, 7), ("z", 8, 7), ("intensity", 12, 7), ("ring", 16, 4),
              ("time", 20, 7)]
    c.put("I", len(fields))
    for name, off, t in fields:
        c.string(name)
        c.put("I", off)
        c.put("B", t)
        c.put("I", 1)
    c.put("B", 0)
    c.put("I", 24)
    c.put("I", 24 * len(points))
    c.put("I", 24 * len(points))
    for x, y, z, i, r, t in points:
        c.b += struct.pack("<ffffHxxf", x, y, z, i, r, t)
    c.put("B", 1)
    return c.data()


def rec(op, content):
    return struct.pack("<BQ", op, len(content)) + content


def mstr(s):
    return struct.pack("<I", len(s)) + s.encode()


def mcap(messages, chunked=True):
    schema = rec(3, struct.pack("<H", 1) + mstr("sensor_msgs/msg/PointCloud2") + mstr("ros2msg") +
                 mstr("std_msgs/Header header\n"))
    channel = rec(4, struct.pack("<HH", 1, 1) + mstr("/sensing/lidar/top/pointcloud_raw") +
                  mstr("cdr") + struct.pack("<I", 0))
    msgs = b"".join(rec(5, struct.pack("<HIQQ", 1, i, t, t) + d)
                    for i, (t, d) in enumerate(messages))
    out = b"\x89MCAP0\r\n" + rec(1, mstr("ros2") + mstr("seed"))
    body = schema + channel + msgs
    if chunked:
        t0, t1 = messages[0][0], messages[-1][0]
        out += rec(6, struct.pack("<QQQI", t0, t1, len(body), zlib.crc32(body)) + mstr("") +
                   struct.pack("<Q", len(body)) + body)
    else:
        out += body
    out += rec(15, struct.pack("<I", zlib.crc32(out)))
    footer = struct.pack("<BQQQ", 2, 20, 0, 0) + struct.pack("<I", 0)  # no summary
    return out + footer + b"\x89MCAP0\r\n"


cloud = [(10.0, 0.5, -1.2, 40.0, 3, 0.0), (12.5, -0.5, -1.1, 90.0, 4, 0.001)]
put("mcap", "chunked.mcap", mcap([(100, point_cloud2(cloud)), (200, point_cloud2(cloud, 2))]))
put("mcap", "unchunked.mcap", mcap([(100, point_cloud2(cloud[:1]))], chunked=False))
put("mcap", "empty_cloud.mcap", mcap([(5, point_cloud2([]))]))


# --- ros2_objects (Autoware's DetectedObjects and tier4's ...WithFeature in CDR) -------------
# Field order from autoware_perception_msgs and tier4_perception_msgs (sensors/.../ros2_objects.hpp).
def detected_object(c, x, y, label=1, footprint=()):
    c.put("f", 0.9)  # existence_probability
    c.put("I", 1)
    c.put("B", label)
    c.put("f", 0.8)
    for v in (x, y, 0.0, 0.0, 0.0, 0.0, 1.0) + (0.0,) * 36:  # position, orientation, covariance
        c.put("d", v)
    c.put("B", 0)  # has_position_covariance
    c.put("B", 2)  # orientation_availability: AVAILABLE
    for v in (1.0, 0.0, 0.0, 0.0, 0.0, 0.0) + (0.0,) * 36:  # linear, angular, covariance
        c.put("d", v)
    c.put("B", 1)
    c.put("B", 0)
    c.put("B", 2 if footprint else 0)  # shape type: POLYGON or BOUNDING_BOX
    c.put("I", len(footprint))
    for p in footprint:
        for v in p:
            c.put("f", v)
    for v in (5.0, 2.0, 2.2):
        c.put("d", v)


def detected_objects(objects, with_feature=False):
    c = Cdr()
    c.put("i", 3)
    c.put("I", 500)
    c.string("base_link")
    c.put("I", len(objects))
    for o in objects:
        detected_object(c, *o)
        if with_feature:  # feature.cluster (an empty PointCloud2) and feature.roi
            cloud = point_cloud2([])[4:]
            c.b += b"\0" * (-len(c.b) % 4) + cloud
            for v in (0, 0, 0, 0):
                c.put("I", v)
            c.put("B", 0)
    return c.data()


put("ros2_objects", "two_boxes.cdr", detected_objects([(10.0, 1.0), (-20.0, 3.5, 2)]))
put("ros2_objects", "polygon.cdr",
    detected_objects([(8.0, -2.0, 1, [(2.5, 1.0, 0.0), (-2.5, 1.0, 0.0), (0.0, -1.0, 0.0)])]))
put("ros2_objects", "empty.cdr", detected_objects([]))
put("ros2_objects", "with_feature.cdr", detected_objects([(12.0, 0.5)], with_feature=True))
