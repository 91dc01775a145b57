#pragma once
/// \file run_reader.hpp
/// Reads a run directory written by `tentacle run` (io/run_writer.hpp) into what the viewer serves: the meta JSON
/// (view/run_meta.hpp) and the whole run as one TVF1 buffer (view/tvf1.hpp) with the arrays
///
///   "t"          f64 [F]        snapshot times (shapes.csv)
///   "positions"  f32 [F, P, 3]  x, y, z of each backbone point per snapshot (shapes.csv, m)
///   "angles"     f32 [F, P, 2]  theta, q per point (rad)
///   "series_t"   f64 [R]        timeseries.csv's t column
///   "series"     f32 [R, C]     every timeseries.csv column (C = meta.series), NaN for an empty cell
///
/// Needs DIR/resolved.yaml (read with io's scenario reader), DIR/summary.json and DIR/shapes.csv; DIR/timeseries.csv
/// is optional (R = 0 without it: a sweep's runs). Every problem is reported at once as a diagnostic on the field
/// `run_dir` with the directory as its value ("run_dir = out: not a run directory: missing resolved.yaml,
/// summary.json", "run_dir = out: shapes.csv line 12: ..."), nothing read then.

#include <filesystem>
#include <optional>
#include <string>

#include "tentacle/core/diagnostics.hpp"

namespace tentacle::view {

struct RunAssets {
  std::string name;       ///< the scenario's name
  std::string dir_name;   ///< the directory's last path component
  std::filesystem::path dir;
  std::string meta_json;  ///< view/run_meta.hpp
  std::string frames;     ///< the TVF1 buffer
};

/// Reads `dir`; nullopt (and `diags` holding every problem) when it is not a readable run directory.
std::optional<RunAssets> read_run_directory(const std::filesystem::path& dir, Diagnostics& diags);

}  // namespace tentacle::view
