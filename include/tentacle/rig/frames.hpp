#pragma once
/// \file frames.hpp
/// What crosses between a control runtime and a rig: a sensor frame (rig -> runtime, once per control period),
/// a command frame (runtime -> rig, once per control period), and the layout both agree on at the handshake.
///
/// Units are SI throughout. Sizes are fixed by the layout (RigLayout) when a frame is allocated (make_*_frame),
/// before any loop: filling, encoding and decoding a frame never allocates. Flat arrays are channel-major:
/// element [ch * n + i] is item i of channel ch (ch 0 = theta, 1 = q; a planar arm has one channel).
/// The wire format of each frame is rig/packet.hpp (docs/rig_protocol.md).

#include <array>
#include <cstdint>
#include <vector>

namespace tentacle::rig {

/// The shape of the frames: what the rig measures and actuates. The runtime derives the layout it expects from
/// its scenario (rig_layout in rig/frame_mapping.hpp) and refuses a rig that announces another one.
struct RigLayout {
  int n_channels = 1;  ///< 1 (planar) or 2 (theta, q)
  int n_sensors = 0;   ///< angle-network sensors per channel (0: none)
  int n_films = 0;     ///< thick-film curvature sensors (one per segment on the vertebra chain; 0: none)
  int n_segments = 0;  ///< pneumatic lock segments (pressure sensors and valves; 0: none)
  int n_links = 0;     ///< angle samples per channel the rig reports (chain: vertebra angles; distributed: node
                       ///< angles; the runtime designs each phase from them, as the simulation does)
  bool has_tip = false;  ///< a tip curvature sensor
  bool operator==(const RigLayout&) const = default;
};

/// Bits of SensorFrame::flags.
enum SensorFlags : std::uint32_t {
  kSensorRigSafe = 1u << 0,      ///< the rig is in its safe state (it applied a safe command, or its own watchdog)
  kSensorPlantStopped = 1u << 1, ///< the (simulated) plant stopped: the end of its scenario, or a failure
  kSensorPlantFailed = 1u << 2,  ///< with kSensorPlantStopped: it stopped early (a numerical failure, an interrupt)
};

/// One sample of the rig's sensors.
struct SensorFrame {
  std::uint32_t sequence = 0;    ///< incremented by the rig for every new sample (RFC 1982 serial arithmetic)
  std::int64_t timestamp_ns = 0; ///< the rig's clock at the sample, ns (the simulated rig: simulated time)
  std::uint32_t flags = 0;       ///< SensorFlags
  std::uint32_t ack_sequence = 0;  ///< sequence of the last command the rig applied (0: none yet)
  std::vector<double> angles;    ///< absolute angle samples (n_channels * n_links), rad, the paper's (2.2): theta
                                 ///< then q; at rest along +Z both pi/2 (the joint encoders' sum from the base)
  std::vector<double> y;         ///< angle-network readings y_i (n_channels * n_sensors), rad m
  std::vector<double> y_rate;    ///< their rates (n_channels * n_sensors), rad m / s
  std::array<double, 2> kappa_m{0.0, 0.0};       ///< tip curvature per channel, rad/m (0 without a tip sensor)
  std::array<double, 2> kappa_m_rate{0.0, 0.0};  ///< its rate, rad/(m s)
  std::vector<std::int32_t> film_counts;  ///< thick-film bridge ADC counts (n_films), signed, as converted
  std::array<double, 2> motor_position{0.0, 0.0};  ///< motor encoder per channel: pulley angle, rad
  std::array<double, 2> motor_current{0.0, 0.0};   ///< measured motor current per channel, A
  std::vector<double> pressure;  ///< measured segment pressure (n_segments), gauge, Pa
};

/// Bits of CommandFrame::flags.
enum CommandFlags : std::uint32_t {
  kCommandSafe = 1u << 0,  ///< the runtime's safe state: the rig must apply the safe command as given
  kCommandFinal = 1u << 1, ///< the runtime ends (the last command it will send)
};

/// One actuator command.
struct CommandFrame {
  std::uint32_t sequence = 0;      ///< incremented by the runtime for every command
  std::int64_t timestamp_ns = 0;   ///< the runtime's clock when sent, ns (lockstep: the control instant's time)
  std::uint32_t flags = 0;         ///< CommandFlags
  std::uint32_t ack_sequence = 0;  ///< sequence of the sensor frame this command answers (round trip, lockstep)
  std::array<double, 2> torque{0.0, 0.0};   ///< boundary torque command per channel, N m (after the limits)
  std::array<double, 2> current{0.0, 0.0};  ///< the same as a motor current set-point per channel, A (clamped)
  std::vector<double> pressure;    ///< valve pressure command per segment (n_segments), gauge, Pa
};

/// The handshake (rig/packet.hpp kHello, kRigInfo): the runtime announces the layout and period it runs, the rig
/// answers with its own; the runtime refuses a rig whose layout or period differ.
struct LinkInfo {
  RigLayout layout;
  std::int64_t period_ns = 0;  ///< control period, ns
  std::uint32_t mode = 0;      ///< 0 real time, 1 lockstep (the rig's answer says which it runs)
};

/// Frames sized for `layout`, zero-filled.
SensorFrame make_sensor_frame(const RigLayout& layout);
CommandFrame make_command_frame(const RigLayout& layout);

}  // namespace tentacle::rig
