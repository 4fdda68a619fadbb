// The MAVLink messages the gym speaks, one table per message: id, CRC_EXTRA and the fields in
// the order of mavlink/mavlink message_definitions/v1.0/{minimal,common}.xml (names, types and
// units as there). message_table.h derives the wire order, offsets and lengths; messages.cc
// checks every CRC_EXTRA below against the one computed from its table.
// Frames: PX4's (NED positions and velocities, FRD body rates; docs/mavlink.md).
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

#include "mavlink/message_table.h"

namespace airpilot::mavlink {

struct Heartbeat {
  static constexpr uint32_t kId = 0;
  static constexpr uint8_t kCrcExtra = 50;
  static constexpr std::string_view kName = "HEARTBEAT";
  uint8_t type = 0;       // MAV_TYPE
  uint8_t autopilot = 0;  // MAV_AUTOPILOT
  uint8_t base_mode = 0;  // MAV_MODE_FLAG bits
  uint32_t custom_mode = 0;
  uint8_t system_status = 0;    // MAV_STATE
  uint8_t mavlink_version = 3;  // uint8_t_mavlink_version in the XML
  static constexpr auto Fields() {
    return std::tuple{F("type", &Heartbeat::type),
                      F("autopilot", &Heartbeat::autopilot),
                      F("base_mode", &Heartbeat::base_mode),
                      F("custom_mode", &Heartbeat::custom_mode),
                      F("system_status", &Heartbeat::system_status),
                      F("mavlink_version", &Heartbeat::mavlink_version)};
  }
};

struct SysStatus {
  static constexpr uint32_t kId = 1;
  static constexpr uint8_t kCrcExtra = 124;
  static constexpr std::string_view kName = "SYS_STATUS";
  uint32_t onboard_control_sensors_present = 0;  // MAV_SYS_STATUS_SENSOR bits
  uint32_t onboard_control_sensors_enabled = 0;
  uint32_t onboard_control_sensors_health = 0;
  uint16_t load = 0;                 // [d%]
  uint16_t voltage_battery = 65535;  // [mV], UINT16_MAX: no battery
  int16_t current_battery = -1;      // [cA], -1: unknown
  int8_t battery_remaining = -1;     // [%], -1: unknown
  uint16_t drop_rate_comm = 0;       // [c%]
  uint16_t errors_comm = 0;
  uint16_t errors_count1 = 0;
  uint16_t errors_count2 = 0;
  uint16_t errors_count3 = 0;
  uint16_t errors_count4 = 0;
  uint32_t onboard_control_sensors_present_extended = 0;
  uint32_t onboard_control_sensors_enabled_extended = 0;
  uint32_t onboard_control_sensors_health_extended = 0;
  static constexpr auto Fields() {
    using S = SysStatus;
    return std::tuple{F("onboard_control_sensors_present", &S::onboard_control_sensors_present),
                      F("onboard_control_sensors_enabled", &S::onboard_control_sensors_enabled),
                      F("onboard_control_sensors_health", &S::onboard_control_sensors_health),
                      F("load", &S::load),
                      F("voltage_battery", &S::voltage_battery),
                      F("current_battery", &S::current_battery),
                      F("battery_remaining", &S::battery_remaining),
                      F("drop_rate_comm", &S::drop_rate_comm),
                      F("errors_comm", &S::errors_comm),
                      F("errors_count1", &S::errors_count1),
                      F("errors_count2", &S::errors_count2),
                      F("errors_count3", &S::errors_count3),
                      F("errors_count4", &S::errors_count4),
                      Ext("onboard_control_sensors_present_extended",
                          &S::onboard_control_sensors_present_extended),
                      Ext("onboard_control_sensors_enabled_extended",
                          &S::onboard_control_sensors_enabled_extended),
                      Ext("onboard_control_sensors_health_extended",
                          &S::onboard_control_sensors_health_extended)};
  }
};

struct SystemTime {
  static constexpr uint32_t kId = 2;
  static constexpr uint8_t kCrcExtra = 137;
  static constexpr std::string_view kName = "SYSTEM_TIME";
  uint64_t time_unix_usec = 0;  // [us]
  uint32_t time_boot_ms = 0;    // [ms]
  static constexpr auto Fields() {
    return std::tuple{F("time_unix_usec", &SystemTime::time_unix_usec),
                      F("time_boot_ms", &SystemTime::time_boot_ms)};
  }
};

struct SetMode {
  static constexpr uint32_t kId = 11;
  static constexpr uint8_t kCrcExtra = 89;
  static constexpr std::string_view kName = "SET_MODE";
  uint8_t target_system = 0;
  uint8_t base_mode = 0;  // MAV_MODE
  uint32_t custom_mode = 0;
  static constexpr auto Fields() {
    return std::tuple{F("target_system", &SetMode::target_system),
                      F("base_mode", &SetMode::base_mode), F("custom_mode", &SetMode::custom_mode)};
  }
};

struct Attitude {
  static constexpr uint32_t kId = 30;
  static constexpr uint8_t kCrcExtra = 39;
  static constexpr std::string_view kName = "ATTITUDE";
  uint32_t time_boot_ms = 0;                          // [ms]
  float roll = 0, pitch = 0, yaw = 0;                 // [rad], body FRD -> NED, 3-2-1
  float rollspeed = 0, pitchspeed = 0, yawspeed = 0;  // [rad/s], FRD
  static constexpr auto Fields() {
    using A = Attitude;
    return std::tuple{F("time_boot_ms", &A::time_boot_ms),
                      F("roll", &A::roll),
                      F("pitch", &A::pitch),
                      F("yaw", &A::yaw),
                      F("rollspeed", &A::rollspeed),
                      F("pitchspeed", &A::pitchspeed),
                      F("yawspeed", &A::yawspeed)};
  }
};

struct AttitudeQuaternion {
  static constexpr uint32_t kId = 31;
  static constexpr uint8_t kCrcExtra = 246;
  static constexpr std::string_view kName = "ATTITUDE_QUATERNION";
  uint32_t time_boot_ms = 0;                          // [ms]
  float q1 = 1, q2 = 0, q3 = 0, q4 = 0;               // w, x, y, z: body FRD -> NED
  float rollspeed = 0, pitchspeed = 0, yawspeed = 0;  // [rad/s], FRD
  std::array<float, 4> repr_offset_q{};
  static constexpr auto Fields() {
    using A = AttitudeQuaternion;
    return std::tuple{F("time_boot_ms", &A::time_boot_ms),
                      F("q1", &A::q1),
                      F("q2", &A::q2),
                      F("q3", &A::q3),
                      F("q4", &A::q4),
                      F("rollspeed", &A::rollspeed),
                      F("pitchspeed", &A::pitchspeed),
                      F("yawspeed", &A::yawspeed),
                      Ext("repr_offset_q", &A::repr_offset_q)};
  }
};

struct LocalPositionNed {
  static constexpr uint32_t kId = 32;
  static constexpr uint8_t kCrcExtra = 185;
  static constexpr std::string_view kName = "LOCAL_POSITION_NED";
  uint32_t time_boot_ms = 0;     // [ms]
  float x = 0, y = 0, z = 0;     // [m], NED
  float vx = 0, vy = 0, vz = 0;  // [m/s], NED
  static constexpr auto Fields() {
    using L = LocalPositionNed;
    return std::tuple{F("time_boot_ms", &L::time_boot_ms),
                      F("x", &L::x),
                      F("y", &L::y),
                      F("z", &L::z),
                      F("vx", &L::vx),
                      F("vy", &L::vy),
                      F("vz", &L::vz)};
  }
};

struct CommandLong {
  static constexpr uint32_t kId = 76;
  static constexpr uint8_t kCrcExtra = 152;
  static constexpr std::string_view kName = "COMMAND_LONG";
  uint8_t target_system = 0;
  uint8_t target_component = 0;
  uint16_t command = 0;  // MAV_CMD
  uint8_t confirmation = 0;
  float param1 = 0, param2 = 0, param3 = 0, param4 = 0, param5 = 0, param6 = 0, param7 = 0;
  static constexpr auto Fields() {
    using C = CommandLong;
    return std::tuple{F("target_system", &C::target_system),
                      F("target_component", &C::target_component),
                      F("command", &C::command),
                      F("confirmation", &C::confirmation),
                      F("param1", &C::param1),
                      F("param2", &C::param2),
                      F("param3", &C::param3),
                      F("param4", &C::param4),
                      F("param5", &C::param5),
                      F("param6", &C::param6),
                      F("param7", &C::param7)};
  }
};

struct CommandAck {
  static constexpr uint32_t kId = 77;
  static constexpr uint8_t kCrcExtra = 143;
  static constexpr std::string_view kName = "COMMAND_ACK";
  uint16_t command = 0;  // MAV_CMD
  uint8_t result = 0;    // MAV_RESULT
  uint8_t progress = 0;  // [%]
  int32_t result_param2 = 0;
  uint8_t target_system = 0;  // the command's sender (PX4's answer_command)
  uint8_t target_component = 0;
  static constexpr auto Fields() {
    using C = CommandAck;
    return std::tuple{F("command", &C::command),
                      F("result", &C::result),
                      Ext("progress", &C::progress),
                      Ext("result_param2", &C::result_param2),
                      Ext("target_system", &C::target_system),
                      Ext("target_component", &C::target_component)};
  }
};

struct SetPositionTargetLocalNed {
  static constexpr uint32_t kId = 84;
  static constexpr uint8_t kCrcExtra = 143;
  static constexpr std::string_view kName = "SET_POSITION_TARGET_LOCAL_NED";
  uint32_t time_boot_ms = 0;  // [ms]
  uint8_t target_system = 0;
  uint8_t target_component = 0;
  uint8_t coordinate_frame = 1;     // MAV_FRAME; 1 = LOCAL_NED
  uint16_t type_mask = 0;           // POSITION_TARGET_TYPEMASK: a set bit ignores that field
  float x = 0, y = 0, z = 0;        // [m]
  float vx = 0, vy = 0, vz = 0;     // [m/s]
  float afx = 0, afy = 0, afz = 0;  // [m/s^2]
  float yaw = 0;                    // [rad]
  float yaw_rate = 0;               // [rad/s]
  static constexpr auto Fields() {
    using S = SetPositionTargetLocalNed;
    return std::tuple{F("time_boot_ms", &S::time_boot_ms),
                      F("target_system", &S::target_system),
                      F("target_component", &S::target_component),
                      F("coordinate_frame", &S::coordinate_frame),
                      F("type_mask", &S::type_mask),
                      F("x", &S::x),
                      F("y", &S::y),
                      F("z", &S::z),
                      F("vx", &S::vx),
                      F("vy", &S::vy),
                      F("vz", &S::vz),
                      F("afx", &S::afx),
                      F("afy", &S::afy),
                      F("afz", &S::afz),
                      F("yaw", &S::yaw),
                      F("yaw_rate", &S::yaw_rate)};
  }
};

struct PositionTargetLocalNed {
  static constexpr uint32_t kId = 85;
  static constexpr uint8_t kCrcExtra = 140;
  static constexpr std::string_view kName = "POSITION_TARGET_LOCAL_NED";
  uint32_t time_boot_ms = 0;  // [ms]
  uint8_t coordinate_frame = 1;
  uint16_t type_mask = 0;
  float x = 0, y = 0, z = 0;
  float vx = 0, vy = 0, vz = 0;
  float afx = 0, afy = 0, afz = 0;
  float yaw = 0;
  float yaw_rate = 0;
  static constexpr auto Fields() {
    using P = PositionTargetLocalNed;
    return std::tuple{F("time_boot_ms", &P::time_boot_ms),
                      F("coordinate_frame", &P::coordinate_frame),
                      F("type_mask", &P::type_mask),
                      F("x", &P::x),
                      F("y", &P::y),
                      F("z", &P::z),
                      F("vx", &P::vx),
                      F("vy", &P::vy),
                      F("vz", &P::vz),
                      F("afx", &P::afx),
                      F("afy", &P::afy),
                      F("afz", &P::afz),
                      F("yaw", &P::yaw),
                      F("yaw_rate", &P::yaw_rate)};
  }
};

struct Timesync {
  static constexpr uint32_t kId = 111;
  static constexpr uint8_t kCrcExtra = 34;
  static constexpr std::string_view kName = "TIMESYNC";
  int64_t tc1 = 0;  // [ns]; 0 in a request
  int64_t ts1 = 0;  // [ns]
  uint8_t target_system = 0;
  uint8_t target_component = 0;
  static constexpr auto Fields() {
    return std::tuple{F("tc1", &Timesync::tc1), F("ts1", &Timesync::ts1),
                      Ext("target_system", &Timesync::target_system),
                      Ext("target_component", &Timesync::target_component)};
  }
};

struct ExtendedSysState {
  static constexpr uint32_t kId = 245;
  static constexpr uint8_t kCrcExtra = 130;
  static constexpr std::string_view kName = "EXTENDED_SYS_STATE";
  uint8_t vtol_state = 0;    // MAV_VTOL_STATE
  uint8_t landed_state = 0;  // MAV_LANDED_STATE
  static constexpr auto Fields() {
    return std::tuple{F("vtol_state", &ExtendedSysState::vtol_state),
                      F("landed_state", &ExtendedSysState::landed_state)};
  }
};

struct StatusText {
  static constexpr uint32_t kId = 253;
  static constexpr uint8_t kCrcExtra = 83;
  static constexpr std::string_view kName = "STATUSTEXT";
  uint8_t severity = 6;         // MAV_SEVERITY; 6 = INFO
  std::array<char, 50> text{};  // not NUL-terminated when all 50 are used
  uint16_t id = 0;
  uint8_t chunk_seq = 0;
  static constexpr auto Fields() {
    return std::tuple{F("severity", &StatusText::severity), F("text", &StatusText::text),
                      Ext("id", &StatusText::id), Ext("chunk_seq", &StatusText::chunk_seq)};
  }
};

// The gym's mocap ground truth (airpilot sitl --mocap; docs/mavlink.md) and a motion-capture
// system's forwarded pose use it with estimator_type = MAV_ESTIMATOR_TYPE_MOCAP.
struct Odometry {
  static constexpr uint32_t kId = 331;
  static constexpr uint8_t kCrcExtra = 91;
  static constexpr std::string_view kName = "ODOMETRY";
  uint64_t time_usec = 0;                             // [us]
  uint8_t frame_id = 0;                               // MAV_FRAME of the pose
  uint8_t child_frame_id = 0;                         // MAV_FRAME of the velocity and rates
  float x = 0, y = 0, z = 0;                          // [m]
  std::array<float, 4> q{1, 0, 0, 0};                 // w, x, y, z
  float vx = 0, vy = 0, vz = 0;                       // [m/s]
  float rollspeed = 0, pitchspeed = 0, yawspeed = 0;  // [rad/s]
  std::array<float, 21> pose_covariance{};            // NaN in [0]: unknown
  std::array<float, 21> velocity_covariance{};
  uint8_t reset_counter = 0;
  uint8_t estimator_type = 0;  // MAV_ESTIMATOR_TYPE
  int8_t quality = 0;          // [%]; -1 invalid, 0 unknown
  static constexpr auto Fields() {
    using O = Odometry;
    return std::tuple{F("time_usec", &O::time_usec),
                      F("frame_id", &O::frame_id),
                      F("child_frame_id", &O::child_frame_id),
                      F("x", &O::x),
                      F("y", &O::y),
                      F("z", &O::z),
                      F("q", &O::q),
                      F("vx", &O::vx),
                      F("vy", &O::vy),
                      F("vz", &O::vz),
                      F("rollspeed", &O::rollspeed),
                      F("pitchspeed", &O::pitchspeed),
                      F("yawspeed", &O::yawspeed),
                      F("pose_covariance", &O::pose_covariance),
                      F("velocity_covariance", &O::velocity_covariance),
                      Ext("reset_counter", &O::reset_counter),
                      Ext("estimator_type", &O::estimator_type),
                      Ext("quality", &O::quality)};
  }
};

// Every message of the codec; the registry (codec.h) and the tests iterate over it.
template <class... M>
struct MessageList {};
using AllMessages =
    MessageList<Heartbeat, SysStatus, SystemTime, SetMode, Attitude, AttitudeQuaternion,
                LocalPositionNed, CommandLong, CommandAck, SetPositionTargetLocalNed,
                PositionTargetLocalNed, Timesync, ExtendedSysState, StatusText, Odometry>;

// Enum values the gym uses (XML; PX4's custom modes: px4_custom_mode.h).
namespace mav {
constexpr uint8_t kTypeQuadrotor = 2, kTypeGcs = 6, kTypeOnboardController = 18;
constexpr uint8_t kAutopilotGeneric = 0, kAutopilotInvalid = 8, kAutopilotPx4 = 12;
constexpr uint8_t kStateStandby = 3, kStateActive = 4, kStateCritical = 5;
constexpr uint8_t kModeFlagCustomModeEnabled = 1, kModeFlagSafetyArmed = 128;
constexpr uint8_t kFrameLocalNed = 1, kFrameBodyNed = 8, kFrameBodyFrd = 12;
constexpr uint8_t kEstimatorTypeMocap = 6;  // MAV_ESTIMATOR_TYPE_MOCAP
constexpr uint16_t kCmdNavLand = 21, kCmdNavTakeoff = 22, kCmdDoSetMode = 176,
                   kCmdComponentArmDisarm = 400, kCmdSetMessageInterval = 511,
                   kCmdRequestMessage = 512;
constexpr uint8_t kResultAccepted = 0, kResultTemporarilyRejected = 1, kResultDenied = 2,
                  kResultUnsupported = 3, kResultFailed = 4;
// SET_POSITION_TARGET_LOCAL_NED type masks (a set bit ignores the field).
constexpr uint16_t kMaskVelocity = 3527, kMaskVelocityYaw = 2503, kMaskVelocityYawRate = 1479,
                   kMaskPositionYaw = 2552, kMaskPosition = 3576;
// PX4 custom_mode = main << 16 | sub << 24.
constexpr uint32_t Px4CustomMode(uint32_t main, uint32_t sub = 0) { return main << 16 | sub << 24; }
constexpr uint8_t kPx4MainManual = 1, kPx4MainAltctl = 2, kPx4MainPosctl = 3, kPx4MainAuto = 4,
                  kPx4MainOffboard = 6;
constexpr uint8_t kPx4AutoTakeoff = 2, kPx4AutoLoiter = 3, kPx4AutoRtl = 5, kPx4AutoLand = 6;
}  // namespace mav

}  // namespace airpilot::mavlink
