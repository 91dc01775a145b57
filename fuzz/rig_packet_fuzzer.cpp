// rig_packet_fuzzer: the rig link's packet decoders (rig/packet.hpp) on arbitrary bytes. Every decoder must
// reject or accept without a crash or a sanitizer report; what it accepts must re-encode to the same bytes
// (the decoders accept exactly the packets the encoders write). A broken round trip aborts.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <span>
#include <vector>

#include "tentacle/rig/packet.hpp"

using namespace tentacle::rig;

namespace {

// {n_channels, n_sensors, n_films, n_segments, n_links, has_tip}
const RigLayout kLayouts[] = {
    {1, 0, 0, 0, 0, false}, {1, 3, 0, 0, 0, true}, {2, 4, 5, 3, 6, true}, {2, 0, 7, 0, 8, false},
    {1, 1, 1, 1, 1, false}, {1, 0, 0, 0, 12, false},
};

std::vector<std::uint8_t>& out_buffer() {
  static std::vector<std::uint8_t> b(kMaxPacketSize);
  return b;
}

void require_same(std::span<const std::uint8_t> in, std::size_t n, const char* what) {
  if (n != in.size() || std::memcmp(out_buffer().data(), in.data(), n) != 0) {
    std::fprintf(stderr, "rig_packet_fuzzer: %s decoded but re-encoded differently (%zu vs %zu bytes)\n", what, n,
                 in.size());
    std::abort();
  }
}

void check_sensor(std::span<const std::uint8_t> in, const RigLayout& l) {
  SensorFrame f = make_sensor_frame(l);
  const SensorFrame before = f;
  const DecodeStatus s = decode_sensor(in, l, f);
  if (s == DecodeStatus::kOk) {
    require_same(in, encode_sensor(f, l, out_buffer()), "sensor");
  } else if (f.y != before.y || f.sequence != before.sequence || f.film_counts != before.film_counts ||
             f.pressure != before.pressure || f.flags != before.flags || f.angles != before.angles ||
             f.ack_sequence != before.ack_sequence) {
    std::fprintf(stderr, "rig_packet_fuzzer: a failed sensor decode (%s) wrote into the frame\n", to_string(s));
    std::abort();
  }
}

void check_command(std::span<const std::uint8_t> in, const RigLayout& l) {
  CommandFrame c = make_command_frame(l);
  const DecodeStatus s = decode_command(in, l, c);
  if (s == DecodeStatus::kOk) {
    require_same(in, encode_command(c, l, out_buffer()), "command");
  } else if (c.sequence != 0 || c.ack_sequence != 0 || c.flags != 0) {
    std::fprintf(stderr, "rig_packet_fuzzer: a failed command decode (%s) wrote into the frame\n", to_string(s));
    std::abort();
  }
}

std::uint16_t u16_at(std::span<const std::uint8_t> in, std::size_t at) {
  return static_cast<std::uint16_t>(in[at] | (in[at + 1] << 8));
}

void check_all(std::span<const std::uint8_t> in) {
  const std::size_t size = in.size();
  PacketHeader h;
  const DecodeStatus hs = decode_header(in, h);
  if (hs == DecodeStatus::kOk && h.payload_length + kHeaderSize + kCrcSize != size) std::abort();

  for (const RigLayout& l : kLayouts) {
    check_sensor(in, l);
    check_command(in, l);
  }
  // the layout the packet itself announces (reaches the float checks of any layout)
  if (hs == DecodeStatus::kOk && h.type == PacketType::kSensor && h.payload_length >= 10) {
    const RigLayout l{u16_at(in, 24), u16_at(in, 26), u16_at(in, 28), u16_at(in, 30), u16_at(in, 32), false};
    if ((l.n_channels == 1 || l.n_channels == 2) && sensor_packet_size(l) == size) check_sensor(in, l);
  }
  if (hs == DecodeStatus::kOk && h.type == PacketType::kCommand && h.payload_length >= 4) {
    const RigLayout l{u16_at(in, 24), 0, 0, u16_at(in, 26), 0, false};
    if ((l.n_channels == 1 || l.n_channels == 2) && command_packet_size(l) == size) check_command(in, l);
  }
  for (const PacketType t : {PacketType::kHello, PacketType::kRigInfo}) {
    LinkInfo info;
    PacketHeader ih;
    if (decode_info(in, t, info, &ih) == DecodeStatus::kOk)
      require_same(in, encode_info(t, info, ih.sequence, ih.timestamp_ns, out_buffer()), "info");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  check_all(std::span<const std::uint8_t>(data, size));
  // the same bytes with a correct CRC: a mutation rarely keeps the CRC right, and the checks behind it (counts,
  // lengths, layouts, values) deserve the fuzzer's attention too
  if (size >= kHeaderSize + kCrcSize && size <= kMaxPacketSize) {
    static std::vector<std::uint8_t> fixed(kMaxPacketSize);
    std::memcpy(fixed.data(), data, size);
    const std::uint32_t c = crc32(std::span<const std::uint8_t>(fixed.data(), size - kCrcSize));
    for (int k = 0; k < 4; ++k) fixed[size - kCrcSize + static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(c >> (8 * k));
    check_all(std::span<const std::uint8_t>(fixed.data(), size));
  }
  return 0;
}
