// SPDX-License-Identifier: MIT
#include "fsd/car/can_io.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "fsd/can/codec.hpp"
#include "fsd/core/angle.hpp"
#include "fsd/io/data_files.hpp"

namespace fsd::car {

namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

/// Physical range the signal's bits can carry (saturation of out-of-range commands).
void representable(const can::Signal& s, double& lo, double& hi) {
  const double n = std::ldexp(1.0, s.length);
  double rlo = 0.0, rhi = n - 1.0;
  if (s.is_signed) {
    rlo = -n / 2.0;
    rhi = n / 2.0 - 1.0;
  }
  lo = std::min(rlo * s.factor + s.offset, rhi * s.factor + s.offset);
  hi = std::max(rlo * s.factor + s.offset, rhi * s.factor + s.offset);
}

}  // namespace

LocalTangentPlane::LocalTangentPlane(const GeoOrigin& o) : o_(o) {
  // WGS84 radii of curvature at the origin's latitude.
  constexpr double a = 6378137.0, e2 = 6.69437999014e-3;
  const double phi = o.latitude_deg * std::numbers::pi / 180.0;
  const double w = std::sqrt(1.0 - e2 * std::sin(phi) * std::sin(phi));
  const double meridian = a * (1.0 - e2) / (w * w * w), prime_vertical = a / w;
  m_per_deg_lat_ = (meridian + o.height_m) * std::numbers::pi / 180.0;
  m_per_deg_lon_ = (prime_vertical + o.height_m) * std::cos(phi) * std::numbers::pi / 180.0;
}

void LocalTangentPlane::to_geodetic(double east_m, double north_m, double& lat_deg, double& lon_deg) const noexcept {
  lat_deg = o_.latitude_deg + north_m / m_per_deg_lat_;
  lon_deg = o_.longitude_deg + east_m / m_per_deg_lon_;
}

void LocalTangentPlane::to_local(double lat_deg, double lon_deg, double& east_m, double& north_m) const noexcept {
  north_m = (lat_deg - o_.latitude_deg) * m_per_deg_lat_;
  east_m = (lon_deg - o_.longitude_deg) * m_per_deg_lon_;
}

bool CarCanOptions::valid(std::string* why) const {
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (!(std::abs(origin.latitude_deg) < 89.0) || !(std::abs(origin.longitude_deg) <= 180.0) ||
      !std::isfinite(origin.height_m))
    return fail("origin: latitude must be in (-89, 89) deg, longitude in [-180, 180] deg, height finite");
  for (double l : {gnss_latency_s, imu_latency_s, gss_latency_s, steering_latency_s})
    if (!(l >= 0.0 && l < 1.0)) return fail("latencies must be in [0, 1) s");
  for (double s : {imu_accel_sigma_mps2, imu_yaw_rate_sigma_radps, gss_velocity_sigma_mps})
    if (!(s >= 0.0) || !std::isfinite(s)) return fail("sensor sigmas must be finite and >= 0");
  if (!(wheel_radius_m > 0.0) || !std::isfinite(wheel_radius_m)) return fail("wheel_radius_m must be > 0");
  return true;
}

std::string_view to_string(FrameStatus s) noexcept {
  switch (s) {
    case FrameStatus::decoded: return "decoded";
    case FrameStatus::own_message: return "own_message";
    case FrameStatus::not_consumed: return "not_consumed";
    case FrameStatus::unknown_id: return "unknown_id";
    case FrameStatus::too_short: return "too_short";
    case FrameStatus::out_of_order: return "out_of_order";
    case FrameStatus::no_fix: return "no_fix";
    case FrameStatus::remote_request: return "remote_request";
  }
  return "invalid";
}

std::size_t FrameCounts::total() const noexcept {
  std::size_t n = 0;
  for (auto c : by_status) n += c;
  return n;
}

std::string FrameCounts::summary() const {
  std::string s;
  for (std::size_t i = 0; i < kFrameStatusCount; ++i) {
    if (i) s += ", ";
    s += std::to_string(by_status[i]) + " " + std::string(to_string(static_cast<FrameStatus>(i)));
  }
  return s;
}

Expected<CarCanIo> CarCanIo::create(std::shared_ptr<const can::Database> db, const CarCanOptions& o) {
  std::string why;
  if (!o.valid(&why)) return Status(StatusCode::invalid_argument, "CarCanOptions: " + why);
  if (!db) return Status(StatusCode::invalid_argument, "CarCanIo: no DBC");
  CarCanIo io;
  io.db_ = std::move(db);
  io.o_ = o;
  io.plane_ = LocalTangentPlane(o.origin);
  Status st;
  auto bind = [&](Msg& m, const char* name, std::initializer_list<const char*> signals) {
    if (!st.ok()) return;
    m.m = io.db_->find_message(name);
    if (!m.m) {
      st = Status(StatusCode::not_found, std::string("the DBC has no message ") + name + " (see data/can/fsd.dbc)");
      return;
    }
    for (const char* s : signals) {
      const can::Signal* sig = m.m->find_signal(s);
      if (!sig) {
        st = Status(StatusCode::not_found, std::string("the DBC's ") + name + " has no signal " + s);
        return;
      }
      m.s.push_back(sig);
    }
  };
  bind(io.gss_, "GSS_Velocity", {"GSS_Vx", "GSS_Vy", "GSS_Slip_Angle", "GSS_Status"});
  bind(io.imu_acc_, "IMU_Acceleration", {"IMU_Ax", "IMU_Ay", "IMU_Az"});
  bind(io.imu_rate_, "IMU_Rate", {"IMU_Wx", "IMU_Wy", "IMU_Wz"});
  bind(io.gnss_pos_, "GNSS_Position", {"GNSS_Latitude", "GNSS_Longitude"});
  bind(io.gnss_fix_, "GNSS_Fix", {"GNSS_Height", "GNSS_Fix_Type", "GNSS_Num_Satellites", "GNSS_Position_Std"});
  bind(io.gnss_head_, "GNSS_Heading", {"GNSS_Heading", "GNSS_Heading_Std", "GNSS_Pitch"});
  bind(io.gnss_vel_, "GNSS_Velocity", {"GNSS_V_North", "GNSS_V_East", "GNSS_V_Up", "GNSS_Velocity_Std"});
  bind(io.steer_fb_, "Steering_Feedback", {"Steer_Angle_Actual", "Steer_Motor_Current", "Steer_Status", "Steer_Fault_Code"});
  bind(io.asb_, "ASMS_EBS_Status", {"ASMS_On", "EBS_State", "SDC_Closed"});
  bind(io.res_, "RES_Status", {"RES_Emergency_Stop", "RES_Go", "RES_Radio_Quality"});
  bind(io.steer_cmd_, "Steering_Command",
       {"Steer_Angle_Request", "Steer_Rate_Limit", "Steer_Enable", "Steer_Counter", "Steer_Checksum"});
  bind(io.torque_, "Torque_Request", {"Torque_Request", "Torque_Limit", "Torque_Counter", "Torque_Checksum"});
  bind(io.as_status_, "AS_Status", {"AS_State", "AMI_Mission", "Lap_Counter", "Cones_Mapped", "AS_Heartbeat"});
  if (!st.ok()) return st;
  return io;
}

Status CarCanIo::encode(const Msg& m, std::initializer_list<double> values, std::vector<can::Frame>& out,
                        bool saturate) const {
  can::Frame f;
  f.id = m.m->id;
  f.extended = m.m->extended;
  f.fd = m.m->fd;
  f.length = m.m->length;
  std::size_t k = 0;
  for (double v : values) {
    const can::Signal& s = *m.s[k++];
    if (saturate) {
      double lo, hi;
      representable(s, lo, hi);
      v = std::clamp(v, lo, hi);
    }
    auto raw = can::physical_to_raw(s, v, /*check_limits=*/false);
    if (!raw) return Status(raw.error().code(), m.m->name + "." + s.name + ": " + raw.error().message());
    can::insert_raw(f.payload(), s, *raw);
  }
  out.push_back(f);
  return Status::ok_status();
}

Status CarCanIo::encode_gnss(const GnssBusReading& r, std::vector<can::Frame>& out) const {
  double lat, lon;
  plane_.to_geodetic(r.east_m, r.north_m, lat, lon);
  double heading = std::fmod(90.0 - r.yaw_rad * kRadToDeg, 360.0);
  if (heading < 0.0) heading += 360.0;
  Status s = encode(gnss_fix_, {r.height_m, double(r.fix_type), double(r.satellites), r.position_std_m}, out);
  if (s.ok()) s = encode(gnss_pos_, {lat, lon}, out);
  if (s.ok()) s = encode(gnss_head_, {heading, r.yaw_std_rad * kRadToDeg, 0.0}, out);
  if (s.ok()) s = encode(gnss_vel_, {r.v_north_mps, r.v_east_mps, r.v_up_mps, r.velocity_std_mps}, out);
  return s;
}

Status CarCanIo::encode_imu(const ImuBusReading& r, std::vector<can::Frame>& out) const {
  Status s = encode(imu_acc_, {r.ax_mps2, r.ay_mps2, r.az_mps2}, out);
  if (s.ok()) s = encode(imu_rate_, {r.wx_radps, r.wy_radps, r.wz_radps}, out);
  return s;
}

Status CarCanIo::encode_gss(const GssBusReading& r, std::vector<can::Frame>& out) const {
  const double slip = std::abs(r.vx_mps) > 0.1 ? std::atan2(r.vy_mps, r.vx_mps) * kRadToDeg : 0.0;
  return encode(gss_, {r.vx_mps, r.vy_mps, slip, 3.0}, out);
}

Status CarCanIo::encode_steering_feedback(double steer_rad, std::vector<can::Frame>& out) const {
  return encode(steer_fb_, {steer_rad, 0.0, 2.0, 0.0}, out);
}

Status CarCanIo::encode_as(const AsBusSignals& a, std::vector<can::Frame>& out) const {
  Status s = encode(asb_, {a.asms_on ? 1.0 : 0.0, double(a.ebs_state), a.sdc_closed ? 1.0 : 0.0}, out);
  if (s.ok()) s = encode(res_, {a.res_emergency ? 1.0 : 0.0, a.res_go ? 1.0 : 0.0, 100.0}, out);
  return s;
}

FrameStatus CarCanIo::decode(const can::Frame& f, std::int64_t time_ns, CarInputs& in) noexcept {
  using namespace fsd::estimation;
  const bool late = time_ns < last_time_ns_;
  last_time_ns_ = std::max(last_time_ns_, time_ns);
  const can::Message* m = db_->find_message(f.id, f.extended);
  if (!m) return FrameStatus::unknown_id;
  if (f.rtr) return FrameStatus::remote_request;
  if (f.length < m->length) return FrameStatus::too_short;
  if (m == steer_cmd_.m || m == torque_.m || m == as_status_.m || m->transmitter == "DCU")
    return FrameStatus::own_message;
  const auto d = f.payload();
  auto v = [&](const Msg& msg, std::size_t k) { return can::decode_signal(d, *msg.s[k]); };
  const double t = static_cast<double>(time_ns) * 1e-9;
  const FrameStatus ok = late ? FrameStatus::out_of_order : FrameStatus::decoded;
  if (m == gss_.m) {
    const double sv = o_.gss_velocity_sigma_mps;
    in.samples.push_back(GssSample{t - o_.gss_latency_s, Eigen::Vector2d(v(gss_, 0), v(gss_, 1)),
                                   Eigen::Matrix2d::Identity() * std::max(sv * sv, 1e-6)});
  } else if (m == imu_acc_.m) {
    const double sa = o_.imu_accel_sigma_mps2;
    in.samples.push_back(ImuAccelSample{t - o_.imu_latency_s, Eigen::Vector2d(v(imu_acc_, 0), v(imu_acc_, 1)),
                                        Eigen::Matrix2d::Identity() * std::max(sa * sa, 1e-6)});
  } else if (m == imu_rate_.m) {
    const double sr = o_.imu_yaw_rate_sigma_radps;
    in.samples.push_back(ImuYawRateSample{t - o_.imu_latency_s, v(imu_rate_, 2), std::max(sr * sr, 1e-8)});
  } else if (m == gnss_fix_.m) {
    fix_type_ = static_cast<int>(v(gnss_fix_, 1));
    fix_std_m_ = v(gnss_fix_, 3);
  } else if (m == gnss_pos_.m) {
    if (fix_type_ == 0 || fix_std_m_ <= 0.0) return FrameStatus::no_fix;
    double e, n;
    plane_.to_local(v(gnss_pos_, 0), v(gnss_pos_, 1), e, n);
    in.samples.push_back(GnssPositionSample{t - o_.gnss_latency_s, Eigen::Vector2d(e, n),
                                            Eigen::Matrix2d::Identity() * fix_std_m_ * fix_std_m_});
  } else if (m == gnss_head_.m) {
    if (fix_type_ == 0) return FrameStatus::no_fix;
    heading_yaw_ = wrap_angle(deg_to_rad(90.0 - v(gnss_head_, 0)));
    have_heading_ = true;
    const double sy = deg_to_rad(v(gnss_head_, 1));
    in.samples.push_back(GnssHeadingSample{t - o_.gnss_latency_s, heading_yaw_, sy * sy});
  } else if (m == gnss_vel_.m) {
    if (fix_type_ == 0 || !have_heading_) return FrameStatus::no_fix;
    // The receiver reports earth-frame velocity; the filter wants it in the vehicle
    // frame, rotated with the measured heading (as SensorBridge does in the simulator).
    const double ve = v(gnss_vel_, 1), vn = v(gnss_vel_, 0), sv = v(gnss_vel_, 3);
    const double c = std::cos(heading_yaw_), s = std::sin(heading_yaw_);
    in.samples.push_back(GnssVelocitySample{t - o_.gnss_latency_s,
                                            Eigen::Vector2d(c * ve + s * vn, -s * ve + c * vn),
                                            Eigen::Matrix2d::Identity() * sv * sv});
  } else if (m == steer_fb_.m) {
    in.steer_rad = v(steer_fb_, 0);
    in.have_steer = true;
    in.samples.push_back(SteeringSample{t - o_.steering_latency_s, in.steer_rad});
  } else if (m == asb_.m) {
    in.as.asms_on = v(asb_, 0) > 0.5;
    in.as.ebs_state = static_cast<int>(v(asb_, 1));
    in.as.sdc_closed = v(asb_, 2) > 0.5;
    in.have_as = true;
  } else if (m == res_.m) {
    in.as.res_emergency = v(res_, 0) > 0.5;
    in.as.res_go = v(res_, 1) > 0.5;
    in.have_res = true;
  } else {
    return FrameStatus::not_consumed;
  }
  return ok;
}

mission::AsInputs CarCanIo::as_inputs(const CarInputs& in, double t_s) noexcept {
  mission::AsInputs a;
  a.t_s = t_s;
  a.asms_on = in.have_as && in.as.asms_on;
  a.ebs_armed = in.have_as && in.as.ebs_state == 1;
  a.mission_selected = true;
  a.go = in.have_res && in.as.res_go;
  // A RES that never spoke is no emergency yet (the AS stays Off without Go); an open
  // shutdown circuit or a pressed stop is.
  a.emergency = (in.have_res && in.as.res_emergency) || (in.have_as && !in.as.sdc_closed);
  return a;
}

std::uint8_t CarCanIo::checksum(const can::Frame& f) noexcept {
  std::uint8_t x = 0;
  for (std::size_t i = 0; i < f.length; ++i)
    if (i != 5) x ^= f.data[i];
  return x;
}

void CarCanIo::encode_commands(double steer_rad, double force_N, bool steer_enable, mission::AsState state,
                               mission::MissionKind mission, int laps, std::vector<can::Frame>& out) {
  const double counter = static_cast<double>(counter_ & 0x0Fu);
  ++counter_;
  auto with_checksum = [&](std::size_t first) {
    can::Frame& f = out[first];
    f.data[5] = checksum(f);
  };
  int ami = 0;
  switch (mission) {
    case mission::MissionKind::acceleration: ami = 1; break;
    case mission::MissionKind::skidpad: ami = 2; break;
    case mission::MissionKind::autocross: ami = 3; break;
    case mission::MissionKind::trackdrive: ami = 4; break;
    case mission::MissionKind::ebs_test: ami = 5; break;
    case mission::MissionKind::inspection: ami = 6; break;
  }
  const double max_rate = 3.0;  // rad/s: the actuator's limit (VehicleParams: 2 x 0.6 rad / 0.4 s)
  // Saturating encodes cannot fail (every value is clamped into its signal's bits).
  (void)encode(steer_cmd_, {steer_rad, max_rate, steer_enable ? 1.0 : 0.0, counter, 0.0}, out, true);
  with_checksum(out.size() - 1);
  (void)encode(torque_, {force_N * o_.wheel_radius_m, 1000.0, counter, 0.0}, out, true);
  with_checksum(out.size() - 1);
  (void)encode(as_status_, {double(static_cast<int>(state) + 1), double(ami), double(std::clamp(laps, 0, 255)), 0.0,
                            counter},
               out, true);
}

bool CarCanIo::decode_command(const can::Frame& f, CommandValues& out) const {
  const Msg* msg = nullptr;
  for (const Msg* m : {&steer_cmd_, &torque_, &as_status_})
    if (m->m->id == f.id && m->m->extended == f.extended) msg = m;
  if (!msg || f.rtr || f.length < msg->m->length) return false;
  out.message = msg->m->name;
  out.signals.clear();
  for (const can::Signal* s : msg->s) out.signals.emplace_back(s->name, can::decode_signal(f.payload(), *s));
  return true;
}

Expected<std::filesystem::path> default_dbc_path() { return io::data_file("can/fsd.dbc"); }

}  // namespace fsd::car
