// SPDX-License-Identifier: MIT
#include "fsd/car/car_loop.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "fsd/core/cone.hpp"

namespace fsd::car {

namespace {

std::vector<std::string_view> split(std::string_view line, char sep) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t p = line.find(sep, start);
    out.push_back(line.substr(start, p == std::string_view::npos ? std::string_view::npos : p - start));
    if (p == std::string_view::npos) break;
    start = p + 1;
  }
  return out;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

bool parse_double(std::string_view s, double& out) {
  s = trim(s);
  if (s.empty()) return false;
  const std::string tmp(s);
  char* end = nullptr;
  errno = 0;
  out = std::strtod(tmp.c_str(), &end);
  return errno == 0 && end == tmp.c_str() + tmp.size() && std::isfinite(out);
}

template <typename I>
bool parse_int(std::string_view s, I& out) {
  s = trim(s);
  const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return r.ec == std::errc() && r.ptr == s.data() + s.size() && !s.empty();
}

std::int64_t seconds_to_us_ns(double s) { return std::llround(s * 1e6) * 1000; }

/// Calls f(line_number, line) for each line that is not blank or a comment.
template <typename F>
void for_each_line(std::string_view text, F&& f) {
  std::size_t line_no = 0, pos = 0;
  while (pos <= text.size()) {
    const std::size_t nl = text.find('\n', pos);
    const std::string_view line = trim(text.substr(pos, nl == std::string_view::npos ? std::string_view::npos : nl - pos));
    ++line_no;
    if (!line.empty() && line.front() != '#')
      if (!f(line_no, line)) return;
    if (nl == std::string_view::npos) break;
    pos = nl + 1;
  }
}

}  // namespace

// --- cones.csv ---

std::string_view cone_csv_header() noexcept {
  return "frame,arrival_s,capture_s,cones,x_m,y_m,cov_xx_m2,cov_xy_m2,cov_yy_m2,colour\n";
}

void append_cone_frame_csv(std::size_t frame_index, const ConeFrameRecord& f, std::string& out) {
  char buf[256];
  const long long sec = f.arrival_ns / 1000000000, us = (f.arrival_ns % 1000000000) / 1000;
  const int head = std::snprintf(buf, sizeof buf, "%zu,%lld.%06lld,%.9f,%zu", frame_index, sec, us, f.capture_s,
                                 f.cones.size());
  if (f.cones.empty()) {
    out.append(buf, static_cast<std::size_t>(head));
    out += ",,,,,,\n";
    return;
  }
  for (const auto& c : f.cones) {
    out.append(buf, static_cast<std::size_t>(head));
    std::snprintf(buf + head, sizeof buf - static_cast<std::size_t>(head), ",%.9g,%.9g,%.9g,%.9g,%.9g,", c.position_m.x(),
                  c.position_m.y(), c.covariance_m2(0, 0), c.covariance_m2(0, 1), c.covariance_m2(1, 1));
    out += buf + head;
    out += to_string(c.color);
    out += '\n';
  }
}

Expected<std::vector<ConeFrameRecord>> parse_cone_csv(std::string_view text, std::string_view name) {
  std::vector<ConeFrameRecord> frames;
  Status error;
  std::size_t expected_left = 0;  // cones of the current frame still to come
  long long current = -1;
  std::size_t frame_count = 0;
  for_each_line(text, [&](std::size_t n, std::string_view line) {
    auto fail = [&](const std::string& why) {
      error = Status(StatusCode::parse_error, std::string(name) + ":" + std::to_string(n) + ": " + why);
      return false;
    };
    if (line.rfind("frame,", 0) == 0) return true;  // header
    const auto f = split(line, ',');
    if (f.size() != 10) return fail("expected 10 comma-separated fields, got " + std::to_string(f.size()));
    long long index;
    double arrival, capture;
    std::size_t count;
    if (!parse_int(f[0], index) || index < 0) return fail("malformed frame index '" + std::string(f[0]) + "'");
    if (!parse_double(f[1], arrival)) return fail("malformed arrival_s '" + std::string(f[1]) + "'");
    if (!parse_double(f[2], capture)) return fail("malformed capture_s '" + std::string(f[2]) + "'");
    if (!parse_int(f[3], count)) return fail("malformed cone count '" + std::string(f[3]) + "'");
    if (index != current) {
      if (expected_left != 0) return fail("frame " + std::to_string(current) + " ended before its cones did");
      if (!frames.empty() && seconds_to_us_ns(arrival) < frames.back().arrival_ns)
        return fail("arrival_s goes backwards (frames must be in arrival order)");
      current = index;
      ConeFrameRecord r;
      r.arrival_ns = seconds_to_us_ns(arrival);
      r.capture_s = capture;
      r.cones.reserve(count);
      frames.push_back(std::move(r));
      expected_left = frame_count = count;
      if (count == 0) {
        for (std::size_t k = 4; k < 10; ++k)
          if (!trim(f[k]).empty()) return fail("a frame with 0 cones has empty cone fields");
        return true;
      }
    } else if (count != frame_count || expected_left == 0) {
      return fail("cone count differs from the frame's first line, or more cone lines than frame " + std::to_string(index) + "'s count");
    }
    slam::ConeObservation c;
    double v[5];
    const char* names[5] = {"x_m", "y_m", "cov_xx_m2", "cov_xy_m2", "cov_yy_m2"};
    for (int k = 0; k < 5; ++k)
      if (!parse_double(f[4 + k], v[k])) return fail(std::string("malformed ") + names[k] + " '" + std::string(f[4 + k]) + "'");
    const auto colour = parse_cone_color(trim(f[9]));
    if (!colour) return fail("unknown colour '" + std::string(f[9]) + "'");
    if (!(v[2] > 0.0) || !(v[4] > 0.0) || v[2] * v[4] - v[3] * v[3] <= 0.0)
      return fail("covariance is not positive definite");
    c.position_m = {v[0], v[1]};
    c.covariance_m2 << v[2], v[3], v[3], v[4];
    c.color = *colour;
    frames.back().cones.push_back(c);
    --expected_left;
    return true;
  });
  if (!error.ok()) return error;
  if (expected_left != 0)
    return Status(StatusCode::parse_error, std::string(name) + ": the last frame has fewer cone lines than its count");
  return frames;
}

// --- record.yaml ---

std::string RecordMeta::to_yaml() const {
  // yaml-cpp's emitter writes the file: a text value (the track's name, the DBC's path) is
  // quoted and escaped when it needs it, so a colon or a newline in it reads back; numbers
  // have 17 significant digits, which read back to the same double.
  YAML::Emitter o;
  o.SetDoublePrecision(17);
  o << YAML::Comment("fsd-sim --record: what fsd-car --replay needs besides can.log and cones.csv (docs/car.md)");
  o << YAML::BeginMap;
  const auto put = [&o](const char* key, const auto& value) { o << YAML::Key << key << YAML::Value << value; };
  put("format", "fsd-record-1");
  put("mission", mission);
  put("laps", laps);
  put("track", track);
  put("seed", seed);
  put("dbc", dbc);
  put("control_period_ns", control_period_ns);
  put("first_tick_ns", first_tick_ns);
  put("ticks", ticks);
  put("origin_latitude_deg", can.origin.latitude_deg);
  put("origin_longitude_deg", can.origin.longitude_deg);
  put("origin_height_m", can.origin.height_m);
  put("gnss_latency_s", can.gnss_latency_s);
  put("imu_latency_s", can.imu_latency_s);
  put("gss_latency_s", can.gss_latency_s);
  put("steering_latency_s", can.steering_latency_s);
  put("imu_accel_sigma_mps2", can.imu_accel_sigma_mps2);
  put("imu_yaw_rate_sigma_radps", can.imu_yaw_rate_sigma_radps);
  put("gss_velocity_sigma_mps", can.gss_velocity_sigma_mps);
  put("wheel_radius_m", can.wheel_radius_m);
  if (has_cameras()) {
    put("camera_image_scale", camera_image_scale);
    put("camera_yaw_rad", camera_yaw_rad);
    put("camera_latency_s", camera_latency_s);
    put("camera_detector", std::string(to_string(camera_detector)));
  }
  o << YAML::EndMap;
  return std::string(o.c_str()) + "\n";
}

Expected<RecordMeta> parse_record_meta(std::string_view text, std::string_view name) {
  RecordMeta m;
  Status error;
  bool have_ticks = false, have_first = false, have_format = false;
  for_each_line(text, [&](std::size_t n, std::string_view line) {
    auto fail = [&](const std::string& why) {
      error = Status(StatusCode::parse_error, std::string(name) + ":" + std::to_string(n) + ": " + why);
      return false;
    };
    const std::size_t colon = line.find(':');
    if (colon == std::string_view::npos) return fail("expected 'key: value'");
    const std::string key(trim(line.substr(0, colon)));
    const std::string_view value = trim(line.substr(colon + 1));
    auto num = [&](double& d) { return parse_double(value, d) ? true : fail(key + ": malformed number '" + std::string(value) + "'"); };
    auto integer = [&](auto& i) { return parse_int(value, i) ? true : fail(key + ": malformed integer '" + std::string(value) + "'"); };
    if (key == "format") {
      have_format = true;
      return value == "fsd-record-1" ? true : fail("format: expected fsd-record-1, got '" + std::string(value) + "'");
    }
    // Text as to_yaml() writes it: a plain or quoted YAML scalar.
    auto text = [&](std::string& out) {
      try {
        const YAML::Node n = YAML::Load(std::string(value));
        if (!n.IsScalar() && !n.IsNull()) return fail(key + ": expected text, got '" + std::string(value) + "'");
        out = n.IsScalar() ? n.Scalar() : std::string(value);
        return true;
      } catch (const YAML::Exception& e) {
        return fail(key + ": malformed text '" + std::string(value) + "': " + e.msg);
      }
    };
    if (key == "mission") return text(m.mission);
    if (key == "track") return text(m.track);
    if (key == "dbc") return text(m.dbc);
    if (key == "laps") return integer(m.laps);
    if (key == "seed") return integer(m.seed);
    if (key == "control_period_ns") return integer(m.control_period_ns);
    if (key == "first_tick_ns") return have_first = true, integer(m.first_tick_ns);
    if (key == "ticks") return have_ticks = true, integer(m.ticks);
    if (key == "origin_latitude_deg") return num(m.can.origin.latitude_deg);
    if (key == "origin_longitude_deg") return num(m.can.origin.longitude_deg);
    if (key == "origin_height_m") return num(m.can.origin.height_m);
    if (key == "gnss_latency_s") return num(m.can.gnss_latency_s);
    if (key == "imu_latency_s") return num(m.can.imu_latency_s);
    if (key == "gss_latency_s") return num(m.can.gss_latency_s);
    if (key == "steering_latency_s") return num(m.can.steering_latency_s);
    if (key == "imu_accel_sigma_mps2") return num(m.can.imu_accel_sigma_mps2);
    if (key == "imu_yaw_rate_sigma_radps") return num(m.can.imu_yaw_rate_sigma_radps);
    if (key == "gss_velocity_sigma_mps") return num(m.can.gss_velocity_sigma_mps);
    if (key == "wheel_radius_m") return num(m.can.wheel_radius_m);
    if (key == "camera_image_scale") {
      if (!num(m.camera_image_scale)) return false;
      const double k = m.camera_image_scale;
      return k > 0.0 && k <= 1.0 ? true : fail("camera_image_scale must be in (0, 1], got '" + std::string(value) + "'");
    }
    if (key == "camera_yaw_rad") {
      if (!num(m.camera_yaw_rad)) return false;
      return std::isfinite(m.camera_yaw_rad) ? true : fail("camera_yaw_rad must be finite");
    }
    if (key == "camera_latency_s") {
      if (!num(m.camera_latency_s)) return false;
      const double l = m.camera_latency_s;
      return std::isfinite(l) && l >= 0.0 ? true : fail("camera_latency_s must be finite and >= 0, got '" + std::string(value) + "'");
    }
    if (key == "camera_detector") {
      std::string name;
      if (!text(name)) return false;
      if (const std::optional<DetectorType> d = parse_detector_type(name)) { m.camera_detector = *d; return true; }
      return fail("camera_detector must be colour or centernet, got '" + name + "'");
    }
    return fail(key + ": unknown key");
  });
  if (!error.ok()) return error;
  if (!have_format || !have_ticks || !have_first)
    return Status(StatusCode::parse_error, std::string(name) + ": format, first_tick_ns and ticks are required");
  if (m.control_period_ns <= 0 || m.ticks < 0)
    return Status(StatusCode::invalid_argument, std::string(name) + ": control_period_ns must be > 0, ticks >= 0");
  std::string why;
  if (!m.can.valid(&why)) return Status(StatusCode::invalid_argument, std::string(name) + ": " + why);
  return m;
}

// --- the loop ---

Expected<CarLoop> CarLoop::create(const mission::AutonomousSystemOptions& o, CarCanIo io) {
  auto s = mission::AutonomousSystem::create(o);
  if (!s) return s.error();
  CarLoop loop(std::move(*s), std::move(io), o.mission.kind);
  loop.in_.samples.reserve(1024);
  loop.samples_.reserve(1024);
  return loop;
}

FrameStatus CarLoop::receive(const can::Frame& f, std::int64_t time_ns) {
  const FrameStatus s = io_.decode(f, time_ns, in_);
  ++counts_.by_status[static_cast<std::size_t>(s)];
  return s;
}

void CarLoop::receive_cones(ConeFrameRecord f) { pending_cones_.push_back(std::move(f)); }

const mission::StackOutput& CarLoop::step(std::int64_t t_ns, std::vector<can::Frame>& tx) {
  const double t = static_cast<double>(t_ns) * 1e-9;
  // The stack wants the samples in time order; frames arrive in receive order and the
  // sensors' latencies differ, so sort (stable: equal stamps keep the bus order, which
  // pairs a GNSS position with the heading that follows it).
  samples_.swap(in_.samples);
  in_.samples.clear();
  std::stable_sort(samples_.begin(), samples_.end(),
                   [](const auto& a, const auto& b) { return estimation::sample_time(a) < estimation::sample_time(b); });
  stepped_cones_.swap(pending_cones_);
  pending_cones_.clear();
  std::stable_sort(stepped_cones_.begin(), stepped_cones_.end(),
                   [](const auto& a, const auto& b) { return a.capture_s < b.capture_s; });
  frames_.clear();
  for (const auto& c : stepped_cones_) frames_.push_back({c.capture_s, c.cones});
  mission::StackInput x;
  x.t_s = t;
  x.as = CarCanIo::as_inputs(in_, t);
  x.samples = samples_;
  x.cone_frames = frames_;
  x.steer_rad = in_.steer_rad;
  last_ = stack_.step(x);
  t_last_s_ = t;
  io_.encode_commands(last_.steer_rad, last_.force_N, last_.as.may_move, last_.as.state, kind_, last_.laps, tx);
  samples_.clear();
  return last_;
}

std::string_view CarLoop::state_csv_header() noexcept {
  return "t_s,x_m,y_m,yaw_rad,vx_mps,phase,fault,as_state,steer_rad,force_N,laps\n";
}

void CarLoop::append_state_csv(std::string& out) const {
  char buf[320];
  const auto e = stack_.ekf().estimate();
  std::snprintf(buf, sizeof buf, "%.6f,%.4f,%.4f,%.5f,%.4f,%s,%s,%s,%.5f,%.2f,%d\n", t_last_s_, last_.pose.x,
                last_.pose.y, last_.pose.yaw, e.initialized ? e.vx_mps() : 0.0,
                std::string(mission::to_string(last_.phase)).c_str(), std::string(mission::to_string(last_.fault)).c_str(),
                std::string(mission::to_string(last_.as.state)).c_str(), last_.steer_rad, last_.force_N, last_.laps);
  out += buf;
}

Expected<mission::AutonomousSystemOptions> stack_options_for(std::string_view mission_name, int laps) {
  auto kind = mission::parse_mission(mission_name);
  if (!kind) return kind.error();
  mission::AutonomousSystemOptions o;
  o.mission = mission::mission_spec(*kind);
  if (*kind == mission::MissionKind::trackdrive) o.mission.laps = laps;
  std::string why;
  if (!o.valid(&why)) return Status(StatusCode::invalid_argument, "stack options: " + why);
  return o;
}

Expected<std::string> read_text_file(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  if (!f) return Status(StatusCode::not_found, "cannot open " + p.string());
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

}  // namespace fsd::car
