#pragma once
/// \file tvf1.hpp
/// TVF1, the viewer's binary container of numeric arrays (docs/viewer_protocol.md), little-endian:
///
///   bytes 0..3   "TVF1"
///   bytes 4..7   u32 version = 1
///   bytes 8..11  u32 J, the length of the JSON header in bytes
///   J bytes      UTF-8 JSON: {"arrays": [{"name", "dtype": "f32"|"f64"|"i32", "shape": [..], "offset"}], ...extra}
///   zero padding to a multiple of 8 bytes, then the arrays back to back, each at a multiple of 8 bytes from the
///   start of the buffer (zero padding between them); `offset` is that position; an array holds
///   prod(shape) elements in row-major (C) order.
///
/// A recorded run's frames (view/run_reader.hpp) and every live frame (view/live_stream.hpp) are one TVF1 buffer.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace tentacle::view {

enum class Dtype { kF32, kF64, kI32 };

/// "f32", "f64", "i32".
const char* dtype_name(Dtype d);
/// 4 or 8 bytes.
std::size_t dtype_size(Dtype d);

/// One array to encode: `data` points at prod(shape) elements of `dtype` (not owned; read during encode only).
struct TvfArray {
  std::string name;
  Dtype dtype = Dtype::kF32;
  std::vector<std::size_t> shape;
  const void* data = nullptr;
};

/// The TVF1 buffer of `arrays`, in the order given. `extra_json` is the text of a JSON object whose keys are added to
/// the header beside "arrays" (an empty string: none). Throws std::invalid_argument when extra_json is not an object
/// or holds "arrays".
std::string encode_tvf1(const std::vector<TvfArray>& arrays, const std::string& extra_json = {});

}  // namespace tentacle::view
