#pragma once
/// \file packet.hpp
/// The wire format of the rig link (docs/rig_protocol.md is the normative text; this header is its code).
///
/// Every packet, little-endian, serialised field by field (no struct is copied to the wire):
///
///   offset size field
///   0      4    magic          0x54 0x4E 0x54 0x43 ("TNTC"; as a little-endian u32: 0x43544E54)
///   4      2    version        kProtocolVersion (1)
///   6      1    type           PacketType
///   7      1    reserved       0 (rejected otherwise)
///   8      4    sequence       u32, RFC 1982 serial arithmetic (rig/sequence.hpp)
///   12     8    timestamp_ns   i64, ns
///   20     4    payload_length u32, bytes of payload (exactly what the type and its counts imply)
///   24     n    payload        per type, below
///   24+n   4    crc32          CRC-32 (IEEE 802.3, reflected, poly 0xEDB88320, init and xorout 0xFFFFFFFF;
///                              check value of "123456789": 0xCBF43926) over bytes [0, 24 + n)
///
/// Payloads (u16/u32 unsigned, i32 signed two's complement, f64 IEEE 754 binary64, all little-endian):
///   kHello, kRigInfo (24 bytes): u16 n_channels, u16 n_sensors, u16 n_films, u16 n_segments, u8 has_tip,
///       u8 reserved (0), u16 n_links, i64 period_ns, u32 mode
///   kSensor: u16 n_channels, u16 n_sensors, u16 n_films, u16 n_segments, u16 n_links, u16 reserved (0),
///       u32 flags, u32 ack_sequence, f64 angles[nc*nl], f64 y[nc*ns], f64 y_rate[nc*ns], f64 kappa_m[nc], f64 kappa_m_rate[nc], i32 film_counts[nf],
///       f64 motor_position[nc], f64 motor_current[nc], f64 pressure[nseg]
///   kCommand: u16 n_channels, u16 n_segments, u32 flags, u32 ack_sequence,
///       f64 torque[nc], f64 current[nc], f64 pressure[nseg]
///
/// A decoder trusts nothing: a packet is rejected (DecodeStatus, never an exception, never a partial write into
/// the frame) when it is shorter than a header and a CRC, its magic, version, type or reserved byte is wrong, its
/// payload_length disagrees with the datagram size or with what the counts imply, its CRC is wrong, its counts are
/// not the layout the frame was made for (kBadLayout), n_channels is not 1 or 2, or a float is not finite.
/// Encoding and decoding allocate nothing.

#include <cstddef>
#include <cstdint>
#include <span>

#include "tentacle/rig/frames.hpp"

namespace tentacle::rig {

inline constexpr std::uint32_t kMagic = 0x43544E54u;  // bytes "TNTC"
inline constexpr std::uint16_t kProtocolVersion = 1;
inline constexpr std::size_t kHeaderSize = 24;
inline constexpr std::size_t kCrcSize = 4;
inline constexpr std::size_t kInfoPayloadSize = 24;
/// The largest packet (the largest UDP payload over IPv4).
inline constexpr std::size_t kMaxPacketSize = 65507;

enum class PacketType : std::uint8_t { kHello = 1, kRigInfo = 2, kSensor = 3, kCommand = 4 };

enum class DecodeStatus {
  kOk,
  kTooShort,     ///< fewer bytes than a header and a CRC
  kBadMagic,
  kBadVersion,
  kBadType,      ///< unknown type, a reserved byte not 0, or another type than the decoder asked for
  kBadLength,    ///< payload_length disagrees with the datagram or with the payload's counts
  kBadCrc,
  kBadLayout,    ///< valid packet, but its counts are not the frame's layout (or n_channels not 1 or 2)
  kBadValue,     ///< a non-finite float
};
const char* to_string(DecodeStatus s);

/// The header's fields, as decoded.
struct PacketHeader {
  std::uint16_t version = 0;
  PacketType type = PacketType::kSensor;
  std::uint32_t sequence = 0;
  std::int64_t timestamp_ns = 0;
  std::uint32_t payload_length = 0;
};

/// CRC-32 (IEEE 802.3) of `bytes`; crc32 of "123456789" is 0xCBF43926.
std::uint32_t crc32(std::span<const std::uint8_t> bytes) noexcept;

/// Packet sizes for a layout (header + payload + CRC).
std::size_t sensor_packet_size(const RigLayout& layout) noexcept;
std::size_t command_packet_size(const RigLayout& layout) noexcept;
inline constexpr std::size_t info_packet_size() noexcept { return kHeaderSize + kInfoPayloadSize + kCrcSize; }

/// Writes the packet into `out`; returns its size, or 0 when `out` is too small or the frame's vectors do not
/// match a valid layout. No allocation. `layout` must be the frame's (make_*_frame).
std::size_t encode_sensor(const SensorFrame& f, const RigLayout& layout, std::span<std::uint8_t> out) noexcept;
std::size_t encode_command(const CommandFrame& f, const RigLayout& layout, std::span<std::uint8_t> out) noexcept;
/// kHello (runtime -> rig) or kRigInfo (rig -> runtime); sequence and timestamp as given.
std::size_t encode_info(PacketType type, const LinkInfo& info, std::uint32_t sequence, std::int64_t timestamp_ns,
                        std::span<std::uint8_t> out) noexcept;

/// Checks magic, version, reserved byte, lengths and CRC, and reads the header. kOk: the packet is intact (its
/// payload is still unchecked against a layout).
DecodeStatus decode_header(std::span<const std::uint8_t> in, PacketHeader& h) noexcept;
/// Decodes a kSensor packet into `f`, made for `layout`; on any failure `f` is left unchanged.
DecodeStatus decode_sensor(std::span<const std::uint8_t> in, const RigLayout& layout, SensorFrame& f) noexcept;
DecodeStatus decode_command(std::span<const std::uint8_t> in, const RigLayout& layout, CommandFrame& f) noexcept;
/// Decodes kHello or kRigInfo (`type` says which is expected) into `info` (any valid layout accepted).
DecodeStatus decode_info(std::span<const std::uint8_t> in, PacketType type, LinkInfo& info,
                         PacketHeader* header = nullptr) noexcept;

}  // namespace tentacle::rig
