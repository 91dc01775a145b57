// Writes the committed seed corpus of rig_packet_fuzzer (fuzz/corpus/rig_packet/): one valid packet of each
// type for a few layouts. Run once by hand after a change of the wire format:
//   g++ -std=c++20 -Iinclude fuzz/rig_packet_seeds.cpp src/rig/packet.cpp src/rig/frames.cpp -o build/rig_packet_seeds
//   build/rig_packet_seeds fuzz/corpus/rig_packet
#include <cstdio>
#include <string>
#include <vector>

#include "tentacle/rig/packet.hpp"

using namespace tentacle::rig;

static void write(const std::string& path, const std::vector<std::uint8_t>& b, std::size_t n) {
  if (n == 0) return;
  FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return;
  std::fwrite(b.data(), 1, n, f);
  std::fclose(f);
}

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : "fuzz/corpus/rig_packet";
  // {n_channels, n_sensors, n_films, n_segments, n_links, has_tip}
  const RigLayout layouts[] = {{1, 0, 0, 0, 0, false}, {1, 3, 0, 0, 4, true}, {2, 4, 5, 3, 6, true}};
  std::vector<std::uint8_t> b(kMaxPacketSize);
  int k = 0;
  for (const RigLayout& l : layouts) {
    SensorFrame f = make_sensor_frame(l);
    f.sequence = 100u + static_cast<std::uint32_t>(k);
    f.timestamp_ns = 2'000'000 * (k + 1);
    f.ack_sequence = k == 0 ? 0u : 6u + static_cast<std::uint32_t>(k);  // 0: no command applied yet
    for (std::size_t i = 0; i < f.angles.size(); ++i) f.angles[i] = 1.5707963267948966 + 0.05 * static_cast<double>(i);
    for (std::size_t i = 0; i < f.y.size(); ++i) f.y[i] = 0.01 * static_cast<double>(i);
    for (std::size_t i = 0; i < f.film_counts.size(); ++i) f.film_counts[i] = static_cast<std::int32_t>(i) - 2;
    f.kappa_m = {1.5, -0.5};
    f.motor_position = {0.25, -0.25};
    write(dir + "/sensor_" + std::to_string(k), b, encode_sensor(f, l, b));
    CommandFrame c = make_command_frame(l);
    c.sequence = 7u + static_cast<std::uint32_t>(k);
    c.ack_sequence = f.sequence;
    c.flags = k == 1 ? kCommandSafe : 0u;
    c.torque = {0.02, -0.01};
    c.current = {0.4, -0.2};
    for (double& p : c.pressure) p = 5.0e4;
    write(dir + "/command_" + std::to_string(k), b, encode_command(c, l, b));
    const LinkInfo info{l, 1'000'000, static_cast<std::uint32_t>(k % 2)};
    write(dir + "/hello_" + std::to_string(k), b, encode_info(PacketType::kHello, info, 0, 0, b));
    write(dir + "/riginfo_" + std::to_string(k), b, encode_info(PacketType::kRigInfo, info, 1, 5, b));
    ++k;
  }
  return 0;
}
