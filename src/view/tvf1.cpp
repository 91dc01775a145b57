#include "tentacle/view/tvf1.hpp"

#include <cstring>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace tentacle::view {

const char* dtype_name(Dtype d) {
  switch (d) {
    case Dtype::kF32: return "f32";
    case Dtype::kF64: return "f64";
    case Dtype::kI32: return "i32";
  }
  return "f32";
}

std::size_t dtype_size(Dtype d) { return d == Dtype::kF64 ? 8 : 4; }

namespace {
constexpr std::size_t align8(std::size_t n) { return (n + 7) & ~std::size_t{7}; }

void put_u32(std::string& out, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out[at + i] = static_cast<char>((v >> (8 * i)) & 0xffu);
}
}  // namespace

std::string encode_tvf1(const std::vector<TvfArray>& arrays, const std::string& extra_json) {
  static_assert(std::endian::native == std::endian::little, "TVF1 is written on little-endian machines");
  nlohmann::json header = nlohmann::json::object();
  if (!extra_json.empty()) {
    header = nlohmann::json::parse(extra_json);
    if (!header.is_object()) throw std::invalid_argument("TVF1 extra header is not a JSON object");
    if (header.contains("arrays")) throw std::invalid_argument("TVF1 extra header holds \"arrays\"");
  }
  std::vector<std::size_t> bytes(arrays.size());
  for (std::size_t i = 0; i < arrays.size(); ++i) {
    std::size_t n = 1;
    for (std::size_t e : arrays[i].shape) n *= e;
    bytes[i] = n * dtype_size(arrays[i].dtype);
  }
  // The offsets depend on the header's length, which depends on the offsets' digits: iterate to a fixed point
  // (the length only grows, so this ends within a few rounds).
  std::vector<std::size_t> offsets(arrays.size(), 0);
  std::string text;
  for (int round = 0; round < 16; ++round) {
    nlohmann::json list = nlohmann::json::array();
    for (std::size_t i = 0; i < arrays.size(); ++i)
      list.push_back({{"name", arrays[i].name}, {"dtype", dtype_name(arrays[i].dtype)}, {"shape", arrays[i].shape},
                      {"offset", offsets[i]}});
    nlohmann::json h = header;
    h["arrays"] = std::move(list);
    text = h.dump();
    std::size_t at = align8(12 + text.size());
    bool same = true;
    for (std::size_t i = 0; i < arrays.size(); ++i) {
      if (offsets[i] != at) same = false;
      offsets[i] = at;
      at = align8(at + bytes[i]);
    }
    if (same) break;
  }
  std::size_t total = align8(12 + text.size());
  if (!arrays.empty()) total = align8(offsets.back() + bytes.back());
  std::string out(total, '\0');
  std::memcpy(out.data(), "TVF1", 4);
  put_u32(out, 4, 1);
  put_u32(out, 8, static_cast<std::uint32_t>(text.size()));
  std::memcpy(out.data() + 12, text.data(), text.size());
  for (std::size_t i = 0; i < arrays.size(); ++i)
    if (bytes[i] > 0) std::memcpy(out.data() + offsets[i], arrays[i].data, bytes[i]);
  return out;
}

}  // namespace tentacle::view
