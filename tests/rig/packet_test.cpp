// The rig link's wire format (rig/packet.hpp): CRC-32, round trips, the bytes of a known packet, and every
// malformed packet rejected with its status and the frame left unchanged.
#include "tentacle/rig/packet.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

namespace tentacle::rig {
namespace {

using Bytes = std::vector<std::uint8_t>;

std::span<const std::uint8_t> span_of(const Bytes& b) { return {b.data(), b.size()}; }

// {n_channels, n_sensors, n_films, n_segments, n_links, has_tip}
const std::vector<RigLayout> kLayouts = {
    {1, 0, 0, 0, 0, false},  // planar, nothing but the motor
    {1, 3, 0, 0, 0, true},   // planar, angle network and tip, no angle samples
    {2, 4, 5, 3, 6, true},   // spatial, everything
    {2, 0, 7, 0, 8, false},  // spatial, films and angle samples
    {1, 1, 1, 1, 1, false},
    {1, 0, 0, 0, 12, false},  // planar, angle samples only
};

SensorFrame sample_sensor(const RigLayout& l, std::uint32_t seq) {
  SensorFrame f = make_sensor_frame(l);
  f.sequence = seq;
  f.timestamp_ns = -123456789012345 + seq;
  f.flags = kSensorRigSafe | 0x80000000u;
  f.ack_sequence = seq - 3;  // wraps below 3
  // channel-major: theta samples then q samples, around pi/2 (at rest along +Z)
  for (std::size_t i = 0; i < f.angles.size(); ++i)
    f.angles[i] = 1.5707963267948966 + 0.03 * static_cast<double>(i) - 0.1;
  for (std::size_t i = 0; i < f.y.size(); ++i) f.y[i] = 0.01 * static_cast<double>(i) - 0.3;
  for (std::size_t i = 0; i < f.y_rate.size(); ++i) f.y_rate[i] = -1e-300 * static_cast<double>(i + 1);
  for (int c = 0; c < l.n_channels; ++c) {
    const auto k = static_cast<std::size_t>(c);
    f.kappa_m[k] = 1.5 + c;
    f.kappa_m_rate[k] = -2.25 - c;
    f.motor_position[k] = 3.0e5 * (c + 1);
    f.motor_current[k] = -0.0;
  }
  for (std::size_t i = 0; i < f.film_counts.size(); ++i)
    f.film_counts[i] = (i % 2 ? -1 : 1) * static_cast<std::int32_t>(100000 * i + 7);
  if (!f.film_counts.empty()) f.film_counts[0] = std::numeric_limits<std::int32_t>::min();
  for (std::size_t i = 0; i < f.pressure.size(); ++i) f.pressure[i] = 1.0e5 + static_cast<double>(i);
  return f;
}

CommandFrame sample_command(const RigLayout& l, std::uint32_t seq) {
  CommandFrame c = make_command_frame(l);
  c.sequence = seq;
  c.timestamp_ns = 987654321;
  c.flags = kCommandSafe | kCommandFinal;
  c.ack_sequence = seq - 1;
  for (int k = 0; k < l.n_channels; ++k) {
    c.torque[static_cast<std::size_t>(k)] = -0.125 * (k + 1);
    c.current[static_cast<std::size_t>(k)] = 2.5 * (k + 1);
  }
  for (std::size_t i = 0; i < c.pressure.size(); ++i) c.pressure[i] = 2.0e4 * static_cast<double>(i + 1);
  return c;
}

Bytes encode(const SensorFrame& f, const RigLayout& l) {
  Bytes b(sensor_packet_size(l));
  EXPECT_EQ(encode_sensor(f, l, b), b.size());
  return b;
}
Bytes encode(const CommandFrame& c, const RigLayout& l) {
  Bytes b(command_packet_size(l));
  EXPECT_EQ(encode_command(c, l, b), b.size());
  return b;
}
Bytes encode(PacketType t, const LinkInfo& info) {
  Bytes b(info_packet_size());
  EXPECT_EQ(encode_info(t, info, 77, 88, b), b.size());
  return b;
}

bool same(const SensorFrame& a, const SensorFrame& b) {
  auto bits = [](const auto& x, const auto& y) {
    return x.size() == y.size() && (x.empty() || std::memcmp(x.data(), y.data(), x.size() * sizeof(x[0])) == 0);
  };
  return a.sequence == b.sequence && a.timestamp_ns == b.timestamp_ns && a.flags == b.flags &&
         a.ack_sequence == b.ack_sequence && bits(a.angles, b.angles) && bits(a.y, b.y) &&
         bits(a.y_rate, b.y_rate) && bits(a.kappa_m, b.kappa_m) && bits(a.kappa_m_rate, b.kappa_m_rate) &&
         a.film_counts == b.film_counts && bits(a.motor_position, b.motor_position) &&
         bits(a.motor_current, b.motor_current) && bits(a.pressure, b.pressure);
}
bool same(const CommandFrame& a, const CommandFrame& b) {
  return a.sequence == b.sequence && a.timestamp_ns == b.timestamp_ns && a.flags == b.flags &&
         a.ack_sequence == b.ack_sequence && a.torque == b.torque && a.current == b.current && a.pressure == b.pressure;
}

void put_u32(Bytes& b, std::size_t at, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) b[at + static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(v >> (8 * k));
}
void put_u16(Bytes& b, std::size_t at, std::uint16_t v) {
  b[at] = static_cast<std::uint8_t>(v);
  b[at + 1] = static_cast<std::uint8_t>(v >> 8);
}
/// Rewrites the CRC after an edit, so the packet reaches the checks behind the CRC.
void fix_crc(Bytes& b) {
  put_u32(b, b.size() - 4, crc32(std::span<const std::uint8_t>(b.data(), b.size() - 4)));
}

// ---- CRC --------------------------------------------------------------------------------------------------

TEST(Crc32, CheckValue) {
  const std::string s = "123456789";
  EXPECT_EQ(crc32(std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(s.data()), s.size())),
            0xCBF43926u);
  EXPECT_EQ(crc32({}), 0u);
  const Bytes one{0x00};
  EXPECT_EQ(crc32(span_of(one)), 0xD202EF8Du);  // CRC-32 of a single zero byte
}

TEST(DecodeStatusNames, Short) {
  EXPECT_STREQ(to_string(DecodeStatus::kOk), "ok");
  EXPECT_STREQ(to_string(DecodeStatus::kTooShort), "too_short");
  EXPECT_STREQ(to_string(DecodeStatus::kBadMagic), "bad_magic");
  EXPECT_STREQ(to_string(DecodeStatus::kBadVersion), "bad_version");
  EXPECT_STREQ(to_string(DecodeStatus::kBadType), "bad_type");
  EXPECT_STREQ(to_string(DecodeStatus::kBadLength), "bad_length");
  EXPECT_STREQ(to_string(DecodeStatus::kBadCrc), "bad_crc");
  EXPECT_STREQ(to_string(DecodeStatus::kBadLayout), "bad_layout");
  EXPECT_STREQ(to_string(DecodeStatus::kBadValue), "bad_value");
}

// ---- sizes and round trips --------------------------------------------------------------------------------

TEST(PacketSize, FollowsTheCounts) {
  // header 24 + CRC 4 + fixed 20 + angles nc*nl*8 + y, y_rate 2*nc*ns*8 + kappa, rate 2*nc*8 + films 4*nf
  // + motor 2*nc*8 + p 8*nseg
  EXPECT_EQ(sensor_packet_size({1, 0, 0, 0, 0, false}), 24u + 4 + 20 + 16 + 16);
  EXPECT_EQ(sensor_packet_size({1, 0, 0, 0, 7, false}), 24u + 4 + 20 + 7 * 8 + 16 + 16);
  EXPECT_EQ(sensor_packet_size({2, 4, 5, 3, 0, true}), 24u + 4 + 20 + 2 * 8 * 8 + 32 + 20 + 32 + 24);
  EXPECT_EQ(sensor_packet_size({2, 4, 5, 3, 6, true}), 24u + 4 + 20 + 2 * 6 * 8 + 2 * 8 * 8 + 32 + 20 + 32 + 24);
  // the command does not depend on n_links
  EXPECT_EQ(command_packet_size({1, 0, 0, 0, 0, false}), 24u + 4 + 12 + 16);
  EXPECT_EQ(command_packet_size({2, 9, 9, 3, 9, true}), 24u + 4 + 12 + 32 + 24);
  EXPECT_EQ(command_packet_size({2, 9, 9, 3, 0, true}), 24u + 4 + 12 + 32 + 24);
  EXPECT_EQ(info_packet_size(), 52u);
  EXPECT_EQ(sensor_packet_size({3, 0, 0, 0, 0, false}), 0u);
  EXPECT_EQ(command_packet_size({0, 0, 0, 0, 0, false}), 0u);
  EXPECT_EQ(sensor_packet_size({1, -1, 0, 0, 0, false}), 0u);
  EXPECT_EQ(sensor_packet_size({1, 0, 0, 0, -1, false}), 0u);       // n_links is a u16 on the wire
  EXPECT_EQ(sensor_packet_size({1, 0, 0, 0, 0x10000, false}), 0u);
  EXPECT_EQ(sensor_packet_size({1, 0, 0, 0, 0xFFFF, false}), 24u + 4 + 20 + 0xFFFF * 8 + 16 + 16);
}

TEST(PacketRoundTrip, SensorEveryLayout) {
  for (const RigLayout& l : kLayouts) {
    const SensorFrame f = sample_sensor(l, 4000000000u);
    const Bytes b = encode(f, l);
    SensorFrame g = make_sensor_frame(l);
    ASSERT_EQ(decode_sensor(span_of(b), l, g), DecodeStatus::kOk) << l.n_channels << " " << l.n_sensors << " "
                                                                  << l.n_links;
    EXPECT_TRUE(same(f, g)) << l.n_channels << " " << l.n_sensors << " " << l.n_links;
    EXPECT_EQ(g.ack_sequence, 4000000000u - 3);
    EXPECT_EQ(g.angles.size(), static_cast<std::size_t>(l.n_channels * l.n_links));
    PacketHeader h;
    ASSERT_EQ(decode_header(span_of(b), h), DecodeStatus::kOk);
    EXPECT_EQ(h.version, kProtocolVersion);
    EXPECT_EQ(h.type, PacketType::kSensor);
    EXPECT_EQ(h.sequence, f.sequence);
    EXPECT_EQ(h.timestamp_ns, f.timestamp_ns);
    EXPECT_EQ(h.payload_length, b.size() - 28);
    // re-encoding the decoded frame gives the same bytes
    EXPECT_EQ(encode(g, l), b);
  }
}

TEST(PacketRoundTrip, CommandEveryLayout) {
  for (const RigLayout& l : kLayouts) {
    const CommandFrame c = sample_command(l, 17);
    const Bytes b = encode(c, l);
    CommandFrame d = make_command_frame(l);
    ASSERT_EQ(decode_command(span_of(b), l, d), DecodeStatus::kOk);
    EXPECT_TRUE(same(c, d));
    EXPECT_EQ(encode(d, l), b);
  }
}

TEST(PacketRoundTrip, AckSequenceExtremes) {
  const RigLayout l{2, 1, 0, 0, 3, false};
  for (const std::uint32_t ack : {0u, 1u, 0x7FFFFFFFu, 0x80000000u, 0xFFFFFFFFu}) {
    SensorFrame f = sample_sensor(l, 5);
    f.ack_sequence = ack;  // 0: no command applied yet
    SensorFrame g = make_sensor_frame(l);
    g.ack_sequence = 12345;
    ASSERT_EQ(decode_sensor(span_of(encode(f, l)), l, g), DecodeStatus::kOk) << ack;
    EXPECT_EQ(g.ack_sequence, ack);
    EXPECT_TRUE(same(f, g)) << ack;
  }
}

TEST(PacketRoundTrip, AnglesChannelMajorAndExact) {
  // the angles travel bit for bit, theta's n_links samples then q's, subnormals and -0.0 included
  const RigLayout l{2, 0, 0, 0, 3, false};
  SensorFrame f = make_sensor_frame(l);
  ASSERT_EQ(f.angles.size(), 6u);
  f.angles = {1.5707963267948966, 1.6, -0.0, 4.9e-324, -3.141592653589793, 1e300};
  const Bytes b = encode(f, l);
  // on the wire at payload offset 20 in order: the first f64 is pi/2 = 0x3FF921FB54442D18
  const Bytes pi_2 = {0x18, 0x2D, 0x44, 0x54, 0xFB, 0x21, 0xF9, 0x3F};
  EXPECT_TRUE(std::equal(pi_2.begin(), pi_2.end(), b.begin() + 24 + 20));
  SensorFrame g = make_sensor_frame(l);
  ASSERT_EQ(decode_sensor(span_of(b), l, g), DecodeStatus::kOk);
  EXPECT_TRUE(same(f, g));
  EXPECT_TRUE(std::signbit(g.angles[2]));
  EXPECT_EQ(g.angles[3], 4.9e-324);
}

TEST(PacketRoundTrip, OneChannelLeavesTheSecondEntriesZero) {
  const RigLayout l{1, 2, 0, 0, 3, true};
  SensorFrame f = sample_sensor(l, 1);
  f.kappa_m[1] = 9.0;  // not on the wire for one channel
  SensorFrame g = make_sensor_frame(l);
  g.motor_position[1] = 5.0;
  ASSERT_EQ(decode_sensor(span_of(encode(f, l)), l, g), DecodeStatus::kOk);
  EXPECT_EQ(g.kappa_m[0], f.kappa_m[0]);
  EXPECT_EQ(g.kappa_m[1], 0.0);
  EXPECT_EQ(g.motor_position[1], 0.0);
}

TEST(PacketRoundTrip, InfoBothTypes) {
  for (const RigLayout& l : kLayouts) {
    for (const PacketType t : {PacketType::kHello, PacketType::kRigInfo}) {
      const LinkInfo info{l, 1'000'000, t == PacketType::kHello ? 0u : 1u};
      const Bytes b = encode(t, info);
      LinkInfo got;
      PacketHeader h;
      ASSERT_EQ(decode_info(span_of(b), t, got, &h), DecodeStatus::kOk);
      EXPECT_EQ(got.layout, l);
      EXPECT_EQ(got.period_ns, info.period_ns);
      EXPECT_EQ(got.mode, info.mode);
      EXPECT_EQ(h.sequence, 77u);
      EXPECT_EQ(h.timestamp_ns, 88);
      EXPECT_EQ(h.type, t);
      // the other type is refused
      const PacketType other = t == PacketType::kHello ? PacketType::kRigInfo : PacketType::kHello;
      EXPECT_EQ(decode_info(span_of(b), other, got), DecodeStatus::kBadType);
    }
  }
}

// ---- the bytes of a known packet ----------------------------------------------------------------------------

TEST(PacketBytes, CommandMatchesHandWrittenBytes) {
  const RigLayout l{1, 0, 0, 0, 0, false};
  CommandFrame c = make_command_frame(l);
  c.sequence = 0x01020304u;
  c.timestamp_ns = 0x1122334455667788;
  c.flags = kCommandSafe;
  c.ack_sequence = 0xA0B0C0D0u;
  c.torque[0] = 1.0;     // 0x3FF0000000000000
  c.current[0] = -2.0;   // 0xC000000000000000
  const Bytes b = encode(c, l);
  const Bytes expected_body = {
      0x54, 0x4E, 0x54, 0x43,                          // magic "TNTC"
      0x01, 0x00,                                      // version 1
      0x04,                                            // type kCommand
      0x00,                                            // reserved
      0x04, 0x03, 0x02, 0x01,                          // sequence
      0x88, 0x77, 0x66, 0x55, 0x44, 0x33, 0x22, 0x11,  // timestamp_ns
      0x1C, 0x00, 0x00, 0x00,                          // payload_length 28
      0x01, 0x00,                                      // n_channels 1
      0x00, 0x00,                                      // n_segments 0
      0x01, 0x00, 0x00, 0x00,                          // flags: safe
      0xD0, 0xC0, 0xB0, 0xA0,                          // ack_sequence
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xF0, 0x3F,  // torque[0] = 1.0
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xC0,  // current[0] = -2.0
  };
  ASSERT_EQ(b.size(), expected_body.size() + 4);
  EXPECT_TRUE(std::equal(expected_body.begin(), expected_body.end(), b.begin()));
  // the CRC, computed bit by bit here (independent of the table of the codec), little-endian at the end
  std::uint32_t crc = 0xFFFFFFFFu;
  for (const std::uint8_t byte : expected_body) {
    crc ^= byte;
    for (int k = 0; k < 8; ++k) crc = (crc & 1u) ? (crc >> 1) ^ 0xEDB88320u : crc >> 1;
  }
  crc ^= 0xFFFFFFFFu;
  const std::size_t n = expected_body.size();
  EXPECT_EQ(b[n + 0], static_cast<std::uint8_t>(crc));
  EXPECT_EQ(b[n + 1], static_cast<std::uint8_t>(crc >> 8));
  EXPECT_EQ(b[n + 2], static_cast<std::uint8_t>(crc >> 16));
  EXPECT_EQ(b[n + 3], static_cast<std::uint8_t>(crc >> 24));
}

TEST(PacketBytes, SensorMatchesHandWrittenBytes) {
  const RigLayout l{1, 1, 1, 1, 2, false};
  SensorFrame f = make_sensor_frame(l);
  f.sequence = 0x01020304u;
  f.timestamp_ns = 0x1122334455667788;
  f.flags = kSensorRigSafe | kSensorPlantStopped;
  f.ack_sequence = 0xA0B0C0D0u;
  f.angles = {1.0, -2.0};
  f.y = {0.5};
  f.y_rate = {-0.5};
  f.kappa_m[0] = 2.0;
  f.kappa_m_rate[0] = 0.25;
  f.film_counts = {-2};
  f.motor_position[0] = 4.0;
  f.motor_current[0] = -1.0;
  f.pressure = {0.125};
  const Bytes b = encode(f, l);
  const Bytes expected_body = {
      0x54, 0x4E, 0x54, 0x43,                          // magic "TNTC"
      0x01, 0x00,                                      // version 1
      0x03,                                            // type kSensor
      0x00,                                            // reserved
      0x04, 0x03, 0x02, 0x01,                          // sequence
      0x88, 0x77, 0x66, 0x55, 0x44, 0x33, 0x22, 0x11,  // timestamp_ns
      0x60, 0x00, 0x00, 0x00,                          // payload_length 96 = 20 + 16 + 16 + 16 + 4 + 16 + 8
      0x01, 0x00,                                      // n_channels 1
      0x01, 0x00,                                      // n_sensors 1
      0x01, 0x00,                                      // n_films 1
      0x01, 0x00,                                      // n_segments 1
      0x02, 0x00,                                      // n_links 2
      0x00, 0x00,                                      // reserved
      0x03, 0x00, 0x00, 0x00,                          // flags: rig safe, plant stopped
      0xD0, 0xC0, 0xB0, 0xA0,                          // ack_sequence
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xF0, 0x3F,  // angles[0] = 1.0
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xC0,  // angles[1] = -2.0
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xE0, 0x3F,  // y[0] = 0.5
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xE0, 0xBF,  // y_rate[0] = -0.5
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x40,  // kappa_m[0] = 2.0
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xD0, 0x3F,  // kappa_m_rate[0] = 0.25
      0xFE, 0xFF, 0xFF, 0xFF,                          // film_counts[0] = -2
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x10, 0x40,  // motor_position[0] = 4.0
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xF0, 0xBF,  // motor_current[0] = -1.0
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xC0, 0x3F,  // pressure[0] = 0.125
  };
  ASSERT_EQ(b.size(), expected_body.size() + 4);
  EXPECT_TRUE(std::equal(expected_body.begin(), expected_body.end(), b.begin()));
  std::uint32_t crc = 0xFFFFFFFFu;  // bit by bit, as above
  for (const std::uint8_t byte : expected_body) {
    crc ^= byte;
    for (int k = 0; k < 8; ++k) crc = (crc & 1u) ? (crc >> 1) ^ 0xEDB88320u : crc >> 1;
  }
  crc ^= 0xFFFFFFFFu;
  const std::size_t n = expected_body.size();
  EXPECT_EQ(b[n + 0], static_cast<std::uint8_t>(crc));
  EXPECT_EQ(b[n + 1], static_cast<std::uint8_t>(crc >> 8));
  EXPECT_EQ(b[n + 2], static_cast<std::uint8_t>(crc >> 16));
  EXPECT_EQ(b[n + 3], static_cast<std::uint8_t>(crc >> 24));
}

TEST(PacketBytes, InfoPayload) {
  const LinkInfo info{{2, 3, 4, 5, 0x0A0B, true}, 0x0102030405060708, 1};
  const Bytes b = encode(PacketType::kRigInfo, info);
  ASSERT_EQ(b.size(), 52u);
  EXPECT_EQ(b[6], 0x02);                        // type kRigInfo
  EXPECT_EQ(b[20], 24);                         // payload_length
  const Bytes payload(b.begin() + 24, b.begin() + 48);
  const Bytes expected = {0x02, 0x00, 0x03, 0x00, 0x04, 0x00, 0x05, 0x00,  // counts
                          0x01, 0x00,                                      // has_tip, reserved
                          0x0B, 0x0A,                                      // n_links
                          0x08, 0x07, 0x06, 0x05, 0x04, 0x03, 0x02, 0x01,  // period_ns
                          0x01, 0x00, 0x00, 0x00};                         // mode
  EXPECT_EQ(payload, expected);
}

// ---- encoding refusals --------------------------------------------------------------------------------------

TEST(PacketEncode, RefusesSmallBufferAndWrongFrame) {
  const RigLayout l{2, 4, 5, 3, 6, true};
  const SensorFrame f = sample_sensor(l, 1);
  Bytes small(sensor_packet_size(l) - 1);
  EXPECT_EQ(encode_sensor(f, l, small), 0u);
  Bytes big(sensor_packet_size(l) + 10);
  EXPECT_EQ(encode_sensor(f, l, big), sensor_packet_size(l));
  const RigLayout other{2, 3, 5, 3, 6, true};
  EXPECT_EQ(encode_sensor(f, other, big), 0u);  // the frame's y is not the layout's
  // the frame's angles are not the layout's: another n_links, or a vector of the wrong size
  for (const int nl : {0, 5, 7}) {
    RigLayout links = l;
    links.n_links = nl;
    Bytes lb(sensor_packet_size(links) + 100, 0xAB);
    EXPECT_EQ(encode_sensor(f, links, lb), 0u) << nl;
    EXPECT_EQ(lb, Bytes(lb.size(), 0xAB)) << nl << ": nothing written";
  }
  for (const std::size_t n : {std::size_t{0}, std::size_t{6}, std::size_t{11}, std::size_t{13}}) {
    SensorFrame g = f;
    g.angles.assign(n, 1.0);
    EXPECT_EQ(encode_sensor(g, l, big), 0u) << n << " angles";
  }
  {
    const RigLayout none{1, 0, 0, 0, 0, false};
    SensorFrame g = make_sensor_frame(none);
    Bytes nb(sensor_packet_size(none));
    EXPECT_EQ(encode_sensor(g, none, nb), nb.size());
    g.angles = {1.0};  // angles where the layout has none
    EXPECT_EQ(encode_sensor(g, none, nb), 0u);
  }
  Bytes cb(command_packet_size(l));
  EXPECT_EQ(encode_command(make_command_frame({2, 0, 0, 1, 0, false}), l, cb), 0u);
  Bytes ib(info_packet_size());
  EXPECT_EQ(encode_info(PacketType::kSensor, LinkInfo{}, 0, 0, ib), 0u);
  EXPECT_EQ(encode_info(PacketType::kHello, LinkInfo{{3, 0, 0, 0, 0, false}, 0, 0}, 0, 0, ib), 0u);
  EXPECT_EQ(encode_info(PacketType::kHello, LinkInfo{{1, 0, 0, 0, 0x10000, false}, 0, 0}, 0, 0, ib), 0u);
  EXPECT_EQ(encode_info(PacketType::kHello, LinkInfo{{1, 0, 0, 0, -1, false}, 0, 0}, 0, 0, ib), 0u);
  Bytes ib_small(info_packet_size() - 1);
  EXPECT_EQ(encode_info(PacketType::kHello, LinkInfo{}, 0, 0, ib_small), 0u);
}

// ---- malformed packets --------------------------------------------------------------------------------------

class Malformed : public testing::Test {
 protected:
  const RigLayout l{2, 2, 2, 1, 3, true};
  const SensorFrame f = sample_sensor(l, 42);
  const Bytes good = encode(f, l);
  SensorFrame before = sample_sensor(l, 7);  // what the receiver's frame holds before the failed decode

  /// Decodes `b`, expects status `s` and the frame unchanged.
  void expect(const Bytes& b, DecodeStatus s, const std::string& what) {
    SensorFrame g = before;
    EXPECT_EQ(decode_sensor(span_of(b), l, g), s) << what << ": got " << to_string(decode_sensor(span_of(b), l, g));
    EXPECT_TRUE(same(g, before)) << what << ": the frame was written";
  }
};

TEST_F(Malformed, Truncated) {
  for (std::size_t n = 0; n < 28; ++n) expect(Bytes(good.begin(), good.begin() + n), DecodeStatus::kTooShort, "n");
  for (std::size_t n = 28; n < good.size(); ++n)
    expect(Bytes(good.begin(), good.begin() + n), DecodeStatus::kBadLength, "truncated to " + std::to_string(n));
  Bytes longer = good;
  longer.push_back(0);
  expect(longer, DecodeStatus::kBadLength, "one byte more");
}

TEST_F(Malformed, HeaderFields) {
  Bytes b = good;
  b[0] = 'X';
  expect(b, DecodeStatus::kBadMagic, "magic");
  b = good;
  put_u16(b, 4, 2);
  fix_crc(b);
  expect(b, DecodeStatus::kBadVersion, "version 2");
  b = good;
  put_u16(b, 4, 0);
  expect(b, DecodeStatus::kBadVersion, "version 0");
  for (const std::uint8_t t : {0, 5, 255}) {
    b = good;
    b[6] = t;
    fix_crc(b);
    expect(b, DecodeStatus::kBadType, "type " + std::to_string(t));
  }
  b = good;
  b[7] = 1;
  fix_crc(b);
  expect(b, DecodeStatus::kBadType, "reserved byte");
  // a valid packet of another type than asked for
  b = good;
  b[6] = static_cast<std::uint8_t>(PacketType::kCommand);
  fix_crc(b);
  expect(b, DecodeStatus::kBadType, "a command where a sensor frame was expected");
  const Bytes hello = encode(PacketType::kHello, LinkInfo{l, 1000, 0});
  expect(hello, DecodeStatus::kBadType, "a hello");
}

TEST_F(Malformed, ReservedPayloadField) {
  // the u16 after n_links (payload offset 10, packet offset 34) must be 0: any bit of either byte set is bad_type
  for (const std::size_t at : {std::size_t{34}, std::size_t{35}}) {
    for (int bit = 0; bit < 8; ++bit) {
      Bytes b = good;
      b[at] = static_cast<std::uint8_t>(1u << bit);
      fix_crc(b);
      PacketHeader h;
      EXPECT_EQ(decode_header(span_of(b), h), DecodeStatus::kOk);  // intact as a packet
      expect(b, DecodeStatus::kBadType, "reserved byte " + std::to_string(at) + " bit " + std::to_string(bit));
    }
  }
}

TEST_F(Malformed, PayloadLengthOffByOne) {
  const auto n = static_cast<std::uint32_t>(good.size() - 28);
  for (const std::uint32_t v : {n - 1, n + 1, 0u, 0xFFFFFFFFu}) {
    Bytes b = good;
    put_u32(b, 20, v);
    fix_crc(b);
    expect(b, DecodeStatus::kBadLength, "payload_length " + std::to_string(v));
  }
  // payload_length and the datagram agree, but not with the counts (one byte added or removed before the CRC)
  for (const int delta : {-1, +1}) {
    Bytes b(good.begin(), good.end() - 4);
    if (delta > 0) b.push_back(0);
    else b.pop_back();
    b.resize(b.size() + 4);
    put_u32(b, 20, n + static_cast<std::uint32_t>(delta));
    fix_crc(b);
    PacketHeader h;
    EXPECT_EQ(decode_header(span_of(b), h), DecodeStatus::kOk);  // intact as a packet
    expect(b, DecodeStatus::kBadLength, "payload one byte off the counts " + std::to_string(delta));
  }
  // a payload shorter than the counts' fixed part (20 bytes), down to the old 12-byte fixed part and one byte short
  for (const std::size_t n : {std::size_t{6}, std::size_t{12}, std::size_t{19}}) {
    Bytes b(good.begin(), good.begin() + 24 + static_cast<std::ptrdiff_t>(n));
    b.resize(b.size() + 4);
    put_u32(b, 20, static_cast<std::uint32_t>(n));
    fix_crc(b);
    expect(b, DecodeStatus::kBadLength, "a payload of " + std::to_string(n) + " bytes, shorter than its counts");
  }
  // n_links edited (CRC fixed): the counts imply another length
  for (const std::uint16_t nl : {0, 2, 4, 0xFFFF}) {
    Bytes b = good;
    put_u16(b, 32, nl);
    fix_crc(b);
    expect(b, DecodeStatus::kBadLength, "n_links " + std::to_string(nl));
  }
}

TEST_F(Malformed, EveryFlippedBit) {
  for (std::size_t i = 0; i < good.size(); ++i) {
    for (int bit = 0; bit < 8; ++bit) {
      Bytes b = good;
      b[i] ^= static_cast<std::uint8_t>(1u << bit);
      DecodeStatus want = DecodeStatus::kBadCrc;
      if (i < 4) want = DecodeStatus::kBadMagic;
      else if (i < 6) want = DecodeStatus::kBadVersion;
      else if (i == 6) want = (b[6] >= 1 && b[6] <= 4) ? DecodeStatus::kBadCrc : DecodeStatus::kBadType;
      else if (i == 7) want = DecodeStatus::kBadType;
      else if (i >= 20 && i < 24) want = DecodeStatus::kBadLength;
      expect(b, want, "byte " + std::to_string(i) + " bit " + std::to_string(bit));
      PacketHeader h;
      EXPECT_NE(decode_header(span_of(b), h), DecodeStatus::kOk) << i << " " << bit;
    }
  }
}

TEST_F(Malformed, WrongLayout) {
  // the packet of another layout, intact: kBadLayout
  for (const RigLayout& other : {RigLayout{2, 3, 2, 1, 3, true}, RigLayout{1, 2, 2, 1, 3, true},
                                 RigLayout{2, 2, 1, 1, 3, true}, RigLayout{2, 2, 2, 0, 3, true},
                                 RigLayout{2, 2, 2, 1, 0, true}, RigLayout{2, 2, 2, 1, 2, true},
                                 RigLayout{2, 2, 2, 1, 4, true}}) {
    const Bytes b = encode(sample_sensor(other, 1), other);
    expect(b, DecodeStatus::kBadLayout, "layout " + std::to_string(other.n_channels) + "/" +
                                            std::to_string(other.n_sensors) + "/" + std::to_string(other.n_films) +
                                            "/" + std::to_string(other.n_segments) + "/" +
                                            std::to_string(other.n_links));
  }
  // the same packet is fine for the layout it was made for
  {
    const RigLayout other{2, 2, 2, 1, 4, true};
    SensorFrame g = make_sensor_frame(other);
    EXPECT_EQ(decode_sensor(span_of(encode(sample_sensor(other, 1), other)), other, g), DecodeStatus::kOk);
  }
  // n_channels 0 or 3 (with the length recomputed so only the count is wrong)
  for (const std::uint16_t nc : {0, 3}) {
    Bytes b = good;
    put_u16(b, 24, nc);
    fix_crc(b);
    expect(b, DecodeStatus::kBadLayout, "n_channels " + std::to_string(nc));
  }
  // a frame not made for the layout is refused, not written past
  SensorFrame wrong = make_sensor_frame({2, 1, 2, 1, 3, true});
  const SensorFrame copy = wrong;
  EXPECT_EQ(decode_sensor(span_of(good), l, wrong), DecodeStatus::kBadLayout);
  EXPECT_TRUE(same(wrong, copy));
  // a frame whose angles are not the layout's (made for another n_links, or resized) is refused, not written past
  for (const std::size_t n : {std::size_t{0}, std::size_t{3}, std::size_t{4}, std::size_t{5}, std::size_t{7}}) {
    SensorFrame a = sample_sensor(l, 7);
    a.angles.assign(n, 0.25);
    const SensorFrame a_copy = a;
    EXPECT_EQ(decode_sensor(span_of(good), l, a), DecodeStatus::kBadLayout) << n << " angles";
    EXPECT_TRUE(same(a, a_copy)) << n << " angles";
  }
}

TEST_F(Malformed, NonFiniteFloats) {
  // every f64 of the payload in turn (film counts are i32: skipped) made NaN, +inf, -inf
  const std::size_t ny = 2 * 2, na = 2 * 3;
  std::vector<std::size_t> offsets;
  std::size_t at = 24 + 20;
  for (std::size_t k = 0; k < na + 2 * ny + 2 * 2; ++k, at += 8) offsets.push_back(at);
  at += 4 * 2;
  for (std::size_t k = 0; k < 2 * 2 + 1; ++k, at += 8) offsets.push_back(at);
  ASSERT_EQ(at, good.size() - 4);
  for (const std::size_t o : offsets) {
    for (const double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                             -std::numeric_limits<double>::infinity()}) {
      Bytes b = good;
      std::uint64_t u;
      std::memcpy(&u, &bad, 8);
      for (int k = 0; k < 8; ++k) b[o + static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(u >> (8 * k));
      fix_crc(b);
      expect(b, DecodeStatus::kBadValue, "offset " + std::to_string(o));
    }
  }
}

TEST_F(Malformed, NaNAngle) {
  // each angle sample (payload offset 20, 6 of them) a NaN with a payload in its mantissa: bad_value, whatever
  // the sign
  for (std::size_t k = 0; k < 6; ++k) {
    for (const std::uint64_t nan : {0x7FF8000000000000ull, 0xFFF8000000000001ull, 0x7FF0000000000001ull}) {
      Bytes b = good;
      for (int j = 0; j < 8; ++j)
        b[24 + 20 + 8 * k + static_cast<std::size_t>(j)] = static_cast<std::uint8_t>(nan >> (8 * j));
      fix_crc(b);
      expect(b, DecodeStatus::kBadValue, "NaN angle " + std::to_string(k));
    }
  }
  // the largest finite angle is accepted
  Bytes b = good;
  const std::uint64_t max = 0x7FEFFFFFFFFFFFFFull;
  for (int j = 0; j < 8; ++j) b[24 + 20 + static_cast<std::size_t>(j)] = static_cast<std::uint8_t>(max >> (8 * j));
  fix_crc(b);
  SensorFrame g = make_sensor_frame(l);
  ASSERT_EQ(decode_sensor(span_of(b), l, g), DecodeStatus::kOk);
  EXPECT_EQ(g.angles[0], std::numeric_limits<double>::max());
}

TEST(MalformedCommand, StatusesAndFrameUnchanged) {
  const RigLayout l{2, 0, 0, 2, 5, false};
  const Bytes good = encode(sample_command(l, 5), l);
  const CommandFrame before = sample_command(l, 99);
  auto expect = [&](const Bytes& b, DecodeStatus s, const char* what) {
    CommandFrame c = before;
    EXPECT_EQ(decode_command(span_of(b), l, c), s) << what;
    EXPECT_TRUE(same(c, before)) << what;
  };
  expect(Bytes(good.begin(), good.begin() + 10), DecodeStatus::kTooShort, "short");
  Bytes b = good;
  b[40] ^= 0x10;
  expect(b, DecodeStatus::kBadCrc, "flipped");
  b = good;
  put_u16(b, 26, 1);  // n_segments 1: the counts imply 8 bytes less
  fix_crc(b);
  expect(b, DecodeStatus::kBadLength, "segments off");
  const RigLayout other{2, 0, 0, 3, 5, false};
  expect(encode(sample_command(other, 1), other), DecodeStatus::kBadLayout, "other layout");
  b = good;
  put_u16(b, 24, 3);
  fix_crc(b);
  expect(b, DecodeStatus::kBadLayout, "3 channels");
  b = good;
  b[24 + 12 + 8 + 7] = 0x7F;  // torque[1]'s top bytes: 0x7FF... with a non-zero mantissa: NaN
  b[24 + 12 + 8 + 6] = 0xF8;
  fix_crc(b);
  expect(b, DecodeStatus::kBadValue, "NaN torque");
  expect(encode(sample_sensor({2, 0, 0, 2, 5, false}, 1), {2, 0, 0, 2, 5, false}), DecodeStatus::kBadType,
         "a sensor frame");
  // a command does not carry n_links: the same bytes decode for any n_links
  CommandFrame c = make_command_frame({2, 0, 0, 2, 0, false});
  EXPECT_EQ(decode_command(span_of(good), {2, 0, 0, 2, 0, false}, c), DecodeStatus::kOk);
}

TEST(MalformedInfo, Statuses) {
  const LinkInfo info{{1, 2, 3, 4, 5, true}, 500000, 1};
  const Bytes good = encode(PacketType::kRigInfo, info);
  const LinkInfo before{{2, 9, 9, 9, 9, false}, 1, 0};
  auto expect = [&](const Bytes& b, DecodeStatus s, const char* what) {
    LinkInfo got = before;
    PacketHeader h;
    h.sequence = 1234;
    EXPECT_EQ(decode_info(span_of(b), PacketType::kRigInfo, got, &h), s) << what;
    EXPECT_EQ(got.layout, before.layout) << what;
    EXPECT_EQ(got.period_ns, before.period_ns) << what;
    EXPECT_EQ(h.sequence, 1234u) << what;
  };
  struct Edit {
    std::size_t at;
    std::uint8_t v;
    DecodeStatus s;
    const char* what;
  };
  for (const Edit e : {Edit{24, 0, DecodeStatus::kBadLayout, "n_channels 0"},
                       Edit{24, 3, DecodeStatus::kBadLayout, "n_channels 3"},
                       Edit{32, 2, DecodeStatus::kBadValue, "has_tip 2"},
                       Edit{33, 1, DecodeStatus::kBadType, "reserved u8"},
                       Edit{47, 1, DecodeStatus::kBadValue, "mode 2^24 + 1"},
                       Edit{44, 2, DecodeStatus::kBadValue, "mode 2"},
                       Edit{43, 0x80, DecodeStatus::kBadValue, "negative period"}}) {
    Bytes b = good;
    b[e.at] = e.v;
    fix_crc(b);
    expect(b, e.s, e.what);
  }
  Bytes b = good;
  b[30] ^= 1;
  expect(b, DecodeStatus::kBadCrc, "flipped");
  // a longer info payload (payload_length agrees with the datagram) is refused
  Bytes longer(good.begin(), good.end() - 4);
  longer.push_back(0);
  longer.resize(longer.size() + 4);
  put_u32(longer, 20, 25);
  fix_crc(longer);
  expect(longer, DecodeStatus::kBadLength, "25-byte payload");
  LinkInfo got;
  EXPECT_EQ(decode_info(span_of(good), PacketType::kSensor, got), DecodeStatus::kBadType);
  // bytes 34, 35 are n_links now (no longer reserved): any u16 is a valid count
  for (const std::uint16_t nl : {0, 1, 0x0100, 0xFFFF}) {
    b = good;
    put_u16(b, 34, nl);
    fix_crc(b);
    LinkInfo n;
    ASSERT_EQ(decode_info(span_of(b), PacketType::kRigInfo, n), DecodeStatus::kOk) << nl;
    RigLayout want = info.layout;
    want.n_links = nl;
    EXPECT_EQ(n.layout, want) << nl;
  }
}

}  // namespace
}  // namespace tentacle::rig
