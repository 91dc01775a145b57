// The rig link's wire format (rig/packet.hpp, docs/rig_protocol.md): CRC-32, and the field-by-field
// little-endian encoding and validating decoding of the header and the four packet types.
#include "tentacle/rig/packet.hpp"

#include <array>
#include <bit>
#include <cmath>
#include <cstring>

namespace tentacle::rig {

namespace {

// ---- CRC-32 (IEEE 802.3, reflected, poly 0xEDB88320, init and xorout 0xFFFFFFFF) -----------------------------
// Slicing-by-8 (eight bytes a step through eight tables: t[0] the byte-wise table, t[k][i] = the CRC of byte i
// followed by k zero bytes); the same CRC as the byte-wise loop, about four times faster (bench/rig_path_benchmark).
using CrcTables = std::array<std::array<std::uint32_t, 256>, 8>;
constexpr CrcTables make_crc_tables() {
  CrcTables t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? (0xEDB88320u ^ (c >> 1)) : (c >> 1);
    t[0][i] = c;
  }
  for (std::size_t k = 1; k < 8; ++k)
    for (std::size_t i = 0; i < 256; ++i) t[k][i] = (t[k - 1][i] >> 8) ^ t[0][t[k - 1][i] & 0xFFu];
  return t;
}
constexpr CrcTables kCrc = make_crc_tables();

// ---- little-endian writer and reader over a span already checked to be large enough -------------------------
struct Writer {
  std::uint8_t* p;
  std::size_t i = 0;
  void u8(std::uint8_t v) { p[i++] = v; }
  void u16(std::uint16_t v) {
    p[i++] = static_cast<std::uint8_t>(v);
    p[i++] = static_cast<std::uint8_t>(v >> 8);
  }
  void u32(std::uint32_t v) {
    for (int k = 0; k < 4; ++k) p[i++] = static_cast<std::uint8_t>(v >> (8 * k));
  }
  void u64(std::uint64_t v) {
    for (int k = 0; k < 8; ++k) p[i++] = static_cast<std::uint8_t>(v >> (8 * k));
  }
  void i32(std::int32_t v) { u32(static_cast<std::uint32_t>(v)); }
  void i64(std::int64_t v) { u64(static_cast<std::uint64_t>(v)); }
  void f64(double v) { u64(std::bit_cast<std::uint64_t>(v)); }
};

struct Reader {
  const std::uint8_t* p;
  std::size_t i = 0;
  std::uint8_t u8() { return p[i++]; }
  std::uint16_t u16() {
    const auto v = static_cast<std::uint16_t>(p[i] | (p[i + 1] << 8));
    i += 2;
    return v;
  }
  std::uint32_t u32() {
    std::uint32_t v = 0;
    for (int k = 0; k < 4; ++k) v |= static_cast<std::uint32_t>(p[i++]) << (8 * k);
    return v;
  }
  std::uint64_t u64() {
    std::uint64_t v = 0;
    for (int k = 0; k < 8; ++k) v |= static_cast<std::uint64_t>(p[i++]) << (8 * k);
    return v;
  }
  std::int32_t i32() { return static_cast<std::int32_t>(u32()); }
  std::int64_t i64() { return static_cast<std::int64_t>(u64()); }
  double f64() { return std::bit_cast<double>(u64()); }
};

constexpr std::size_t kSensorFixed = 20;   // u16 n_channels, n_sensors, n_films, n_segments, n_links, reserved,
                                           // u32 flags, u32 ack_sequence
constexpr std::size_t kCommandFixed = 12;  // u16 n_channels, u16 n_segments, u32 flags, u32 ack_sequence

bool count_ok(int n) noexcept { return n >= 0 && n <= 0xFFFF; }
bool layout_ok(const RigLayout& l) noexcept {
  return (l.n_channels == 1 || l.n_channels == 2) && count_ok(l.n_sensors) && count_ok(l.n_films) &&
         count_ok(l.n_segments) && count_ok(l.n_links);
}

std::size_t sensor_payload(std::size_t nc, std::size_t ns, std::size_t nf, std::size_t nseg, std::size_t nl) noexcept {
  return kSensorFixed + 8 * (nc * nl) + 8 * (2 * nc * ns) + 8 * (2 * nc) + 4 * nf + 8 * (2 * nc) + 8 * nseg;
}
std::size_t command_payload(std::size_t nc, std::size_t nseg) noexcept {
  return kCommandFixed + 8 * (2 * nc) + 8 * nseg;
}

void write_header(Writer& w, PacketType type, std::uint32_t sequence, std::int64_t timestamp_ns,
                  std::size_t payload) {
  w.u32(kMagic);
  w.u16(kProtocolVersion);
  w.u8(static_cast<std::uint8_t>(type));
  w.u8(0);
  w.u32(sequence);
  w.i64(timestamp_ns);
  w.u32(static_cast<std::uint32_t>(payload));
}

std::size_t finish(Writer& w) {
  const std::uint32_t c = crc32(std::span<const std::uint8_t>(w.p, w.i));
  w.u32(c);
  return w.i;
}

bool finite(double x) noexcept { return std::isfinite(x); }

// The header checks shared by every typed decoder, plus the type the caller expects.
DecodeStatus typed_header(std::span<const std::uint8_t> in, PacketType type, PacketHeader& h) noexcept {
  const DecodeStatus s = decode_header(in, h);
  if (s != DecodeStatus::kOk) return s;
  if (h.type != type) return DecodeStatus::kBadType;
  return DecodeStatus::kOk;
}

}  // namespace

const char* to_string(DecodeStatus s) {
  switch (s) {
    case DecodeStatus::kOk: return "ok";
    case DecodeStatus::kTooShort: return "too_short";
    case DecodeStatus::kBadMagic: return "bad_magic";
    case DecodeStatus::kBadVersion: return "bad_version";
    case DecodeStatus::kBadType: return "bad_type";
    case DecodeStatus::kBadLength: return "bad_length";
    case DecodeStatus::kBadCrc: return "bad_crc";
    case DecodeStatus::kBadLayout: return "bad_layout";
    case DecodeStatus::kBadValue: return "bad_value";
  }
  return "unknown";
}

std::uint32_t crc32(std::span<const std::uint8_t> bytes) noexcept {
  std::uint32_t c = 0xFFFFFFFFu;
  const std::uint8_t* p = bytes.data();
  std::size_t n = bytes.size();
  for (; n >= 8; n -= 8, p += 8) {  // the bytes as two little-endian words, whatever the host's order
    const std::uint32_t lo = c ^ (static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
                                  static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24);
    c = kCrc[7][lo & 0xFFu] ^ kCrc[6][(lo >> 8) & 0xFFu] ^ kCrc[5][(lo >> 16) & 0xFFu] ^ kCrc[4][lo >> 24] ^
        kCrc[3][p[4]] ^ kCrc[2][p[5]] ^ kCrc[1][p[6]] ^ kCrc[0][p[7]];
  }
  for (; n > 0; --n, ++p) c = kCrc[0][(c ^ *p) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

std::size_t sensor_packet_size(const RigLayout& l) noexcept {
  if (!layout_ok(l)) return 0;
  return kHeaderSize +
         sensor_payload(static_cast<std::size_t>(l.n_channels), static_cast<std::size_t>(l.n_sensors),
                        static_cast<std::size_t>(l.n_films), static_cast<std::size_t>(l.n_segments),
                        static_cast<std::size_t>(l.n_links)) +
         kCrcSize;
}

std::size_t command_packet_size(const RigLayout& l) noexcept {
  if (!layout_ok(l)) return 0;
  return kHeaderSize +
         command_payload(static_cast<std::size_t>(l.n_channels), static_cast<std::size_t>(l.n_segments)) + kCrcSize;
}

std::size_t encode_sensor(const SensorFrame& f, const RigLayout& l, std::span<std::uint8_t> out) noexcept {
  const std::size_t size = sensor_packet_size(l);
  if (size == 0 || size > kMaxPacketSize || out.size() < size) return 0;
  const auto nc = static_cast<std::size_t>(l.n_channels);
  const auto ny = nc * static_cast<std::size_t>(l.n_sensors);
  if (f.y.size() != ny || f.y_rate.size() != ny || f.film_counts.size() != static_cast<std::size_t>(l.n_films) ||
      f.pressure.size() != static_cast<std::size_t>(l.n_segments) ||
      f.angles.size() != nc * static_cast<std::size_t>(l.n_links))
    return 0;
  Writer w{out.data()};
  write_header(w, PacketType::kSensor, f.sequence, f.timestamp_ns, size - kHeaderSize - kCrcSize);
  w.u16(static_cast<std::uint16_t>(l.n_channels));
  w.u16(static_cast<std::uint16_t>(l.n_sensors));
  w.u16(static_cast<std::uint16_t>(l.n_films));
  w.u16(static_cast<std::uint16_t>(l.n_segments));
  w.u16(static_cast<std::uint16_t>(l.n_links));
  w.u16(0);
  w.u32(f.flags);
  w.u32(f.ack_sequence);
  for (const double v : f.angles) w.f64(v);
  for (const double v : f.y) w.f64(v);
  for (const double v : f.y_rate) w.f64(v);
  for (std::size_t c = 0; c < nc; ++c) w.f64(f.kappa_m[c]);
  for (std::size_t c = 0; c < nc; ++c) w.f64(f.kappa_m_rate[c]);
  for (const std::int32_t v : f.film_counts) w.i32(v);
  for (std::size_t c = 0; c < nc; ++c) w.f64(f.motor_position[c]);
  for (std::size_t c = 0; c < nc; ++c) w.f64(f.motor_current[c]);
  for (const double v : f.pressure) w.f64(v);
  return finish(w);
}

std::size_t encode_command(const CommandFrame& f, const RigLayout& l, std::span<std::uint8_t> out) noexcept {
  const std::size_t size = command_packet_size(l);
  if (size == 0 || size > kMaxPacketSize || out.size() < size) return 0;
  if (f.pressure.size() != static_cast<std::size_t>(l.n_segments)) return 0;
  const auto nc = static_cast<std::size_t>(l.n_channels);
  Writer w{out.data()};
  write_header(w, PacketType::kCommand, f.sequence, f.timestamp_ns, size - kHeaderSize - kCrcSize);
  w.u16(static_cast<std::uint16_t>(l.n_channels));
  w.u16(static_cast<std::uint16_t>(l.n_segments));
  w.u32(f.flags);
  w.u32(f.ack_sequence);
  for (std::size_t c = 0; c < nc; ++c) w.f64(f.torque[c]);
  for (std::size_t c = 0; c < nc; ++c) w.f64(f.current[c]);
  for (const double v : f.pressure) w.f64(v);
  return finish(w);
}

std::size_t encode_info(PacketType type, const LinkInfo& info, std::uint32_t sequence, std::int64_t timestamp_ns,
                        std::span<std::uint8_t> out) noexcept {
  if (type != PacketType::kHello && type != PacketType::kRigInfo) return 0;
  if (!layout_ok(info.layout) || out.size() < info_packet_size()) return 0;
  Writer w{out.data()};
  write_header(w, type, sequence, timestamp_ns, kInfoPayloadSize);
  w.u16(static_cast<std::uint16_t>(info.layout.n_channels));
  w.u16(static_cast<std::uint16_t>(info.layout.n_sensors));
  w.u16(static_cast<std::uint16_t>(info.layout.n_films));
  w.u16(static_cast<std::uint16_t>(info.layout.n_segments));
  w.u8(info.layout.has_tip ? 1 : 0);
  w.u8(0);
  w.u16(static_cast<std::uint16_t>(info.layout.n_links));
  w.i64(info.period_ns);
  w.u32(info.mode);
  return finish(w);
}

DecodeStatus decode_header(std::span<const std::uint8_t> in, PacketHeader& h) noexcept {
  if (in.size() < kHeaderSize + kCrcSize) return DecodeStatus::kTooShort;
  Reader r{in.data()};
  if (r.u32() != kMagic) return DecodeStatus::kBadMagic;
  const std::uint16_t version = r.u16();
  if (version != kProtocolVersion) return DecodeStatus::kBadVersion;
  const std::uint8_t type = r.u8();
  const std::uint8_t reserved = r.u8();
  if (type < static_cast<std::uint8_t>(PacketType::kHello) || type > static_cast<std::uint8_t>(PacketType::kCommand) ||
      reserved != 0)
    return DecodeStatus::kBadType;
  const std::uint32_t sequence = r.u32();
  const std::int64_t timestamp_ns = r.i64();
  const std::uint32_t payload_length = r.u32();
  if (static_cast<std::uint64_t>(payload_length) + kHeaderSize + kCrcSize != in.size()) return DecodeStatus::kBadLength;
  Reader c{in.data() + kHeaderSize + payload_length};
  if (c.u32() != crc32(in.first(kHeaderSize + payload_length))) return DecodeStatus::kBadCrc;
  h.version = version;
  h.type = static_cast<PacketType>(type);
  h.sequence = sequence;
  h.timestamp_ns = timestamp_ns;
  h.payload_length = payload_length;
  return DecodeStatus::kOk;
}

DecodeStatus decode_sensor(std::span<const std::uint8_t> in, const RigLayout& l, SensorFrame& f) noexcept {
  PacketHeader h;
  if (const DecodeStatus s = typed_header(in, PacketType::kSensor, h); s != DecodeStatus::kOk) return s;
  if (h.payload_length < kSensorFixed) return DecodeStatus::kBadLength;
  Reader r{in.data() + kHeaderSize};
  const std::size_t nc = r.u16(), ns = r.u16(), nf = r.u16(), nseg = r.u16(), nl = r.u16();
  const std::uint16_t reserved = r.u16();
  const std::uint32_t flags = r.u32();
  const std::uint32_t ack = r.u32();
  if (reserved != 0) return DecodeStatus::kBadType;
  if (nc != 1 && nc != 2) return DecodeStatus::kBadLayout;
  if (sensor_payload(nc, ns, nf, nseg, nl) != h.payload_length) return DecodeStatus::kBadLength;
  if (!layout_ok(l) || nc != static_cast<std::size_t>(l.n_channels) || ns != static_cast<std::size_t>(l.n_sensors) ||
      nf != static_cast<std::size_t>(l.n_films) || nseg != static_cast<std::size_t>(l.n_segments) ||
      nl != static_cast<std::size_t>(l.n_links))
    return DecodeStatus::kBadLayout;
  const std::size_t ny = nc * ns;
  // the frame must be the layout's (make_sensor_frame): never write past its vectors
  if (f.y.size() != ny || f.y_rate.size() != ny || f.film_counts.size() != nf || f.pressure.size() != nseg ||
      f.angles.size() != nc * nl)
    return DecodeStatus::kBadLayout;
  // validate every float before writing anything into the frame
  {
    Reader v = r;
    for (std::size_t k = 0; k < nc * nl + 2 * ny + 2 * nc; ++k)
      if (!finite(v.f64())) return DecodeStatus::kBadValue;
    v.i += 4 * nf;
    for (std::size_t k = 0; k < 2 * nc + nseg; ++k)
      if (!finite(v.f64())) return DecodeStatus::kBadValue;
  }
  f.sequence = h.sequence;
  f.timestamp_ns = h.timestamp_ns;
  f.flags = flags;
  f.ack_sequence = ack;
  for (double& v : f.angles) v = r.f64();
  for (double& v : f.y) v = r.f64();
  for (double& v : f.y_rate) v = r.f64();
  f.kappa_m = {0.0, 0.0};
  f.kappa_m_rate = {0.0, 0.0};
  f.motor_position = {0.0, 0.0};
  f.motor_current = {0.0, 0.0};
  for (std::size_t c = 0; c < nc; ++c) f.kappa_m[c] = r.f64();
  for (std::size_t c = 0; c < nc; ++c) f.kappa_m_rate[c] = r.f64();
  for (std::int32_t& v : f.film_counts) v = r.i32();
  for (std::size_t c = 0; c < nc; ++c) f.motor_position[c] = r.f64();
  for (std::size_t c = 0; c < nc; ++c) f.motor_current[c] = r.f64();
  for (double& v : f.pressure) v = r.f64();
  return DecodeStatus::kOk;
}

DecodeStatus decode_command(std::span<const std::uint8_t> in, const RigLayout& l, CommandFrame& f) noexcept {
  PacketHeader h;
  if (const DecodeStatus s = typed_header(in, PacketType::kCommand, h); s != DecodeStatus::kOk) return s;
  if (h.payload_length < kCommandFixed) return DecodeStatus::kBadLength;
  Reader r{in.data() + kHeaderSize};
  const std::size_t nc = r.u16(), nseg = r.u16();
  const std::uint32_t flags = r.u32();
  const std::uint32_t ack = r.u32();
  if (nc != 1 && nc != 2) return DecodeStatus::kBadLayout;
  if (command_payload(nc, nseg) != h.payload_length) return DecodeStatus::kBadLength;
  if (!layout_ok(l) || nc != static_cast<std::size_t>(l.n_channels) || nseg != static_cast<std::size_t>(l.n_segments) ||
      f.pressure.size() != nseg)
    return DecodeStatus::kBadLayout;
  {
    Reader v = r;
    for (std::size_t k = 0; k < 2 * nc + nseg; ++k)
      if (!finite(v.f64())) return DecodeStatus::kBadValue;
  }
  f.sequence = h.sequence;
  f.timestamp_ns = h.timestamp_ns;
  f.flags = flags;
  f.ack_sequence = ack;
  f.torque = {0.0, 0.0};
  f.current = {0.0, 0.0};
  for (std::size_t c = 0; c < nc; ++c) f.torque[c] = r.f64();
  for (std::size_t c = 0; c < nc; ++c) f.current[c] = r.f64();
  for (double& v : f.pressure) v = r.f64();
  return DecodeStatus::kOk;
}

DecodeStatus decode_info(std::span<const std::uint8_t> in, PacketType type, LinkInfo& info,
                         PacketHeader* header) noexcept {
  if (type != PacketType::kHello && type != PacketType::kRigInfo) return DecodeStatus::kBadType;
  PacketHeader h;
  if (const DecodeStatus s = typed_header(in, type, h); s != DecodeStatus::kOk) return s;
  if (h.payload_length != kInfoPayloadSize) return DecodeStatus::kBadLength;
  Reader r{in.data() + kHeaderSize};
  LinkInfo out;
  out.layout.n_channels = r.u16();
  out.layout.n_sensors = r.u16();
  out.layout.n_films = r.u16();
  out.layout.n_segments = r.u16();
  const std::uint8_t has_tip = r.u8();
  const std::uint8_t reserved8 = r.u8();
  out.layout.n_links = r.u16();
  out.period_ns = r.i64();
  out.mode = r.u32();
  if (reserved8 != 0) return DecodeStatus::kBadType;
  if (out.layout.n_channels != 1 && out.layout.n_channels != 2) return DecodeStatus::kBadLayout;
  if (has_tip > 1 || out.period_ns < 0 || out.mode > 1) return DecodeStatus::kBadValue;
  out.layout.has_tip = has_tip == 1;
  info = out;
  if (header != nullptr) *header = h;
  return DecodeStatus::kOk;
}

}  // namespace tentacle::rig
