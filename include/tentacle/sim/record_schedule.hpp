#pragma once
/// \file record_schedule.hpp
/// Which states of a run are recorded: the rows of timeseries.csv and the snapshots of shapes.csv
/// (io/run_writer.hpp). The run-directory writer and any in-memory recorder (the Python binding's) use this
/// one schedule, so they record exactly the same steps.
///
///   RecordSchedule rs(spec, model);                  // allocates (the snapshot steps), off the loop
///   // for every state an observer sees, in order (on_start: k = d.step, then every on_step):
///   if (rs.row_due(k)) record_row(...);
///   if (rs.snapshot_due(k)) record_shape(...);
///
/// Rows: every `output.sample_every` seconds, i.e. every `every()` = max(1, round(sample_every / dt)) steps
/// (1 when sample_every = 0), counted from step 0, plus the last step of the scenario (Model::total_steps).
/// Snapshots: the steps round(t / dt) of `output.snapshots`, and with `output.snapshot_every` > 0 the steps
/// 0, K, 2K, ... <= total_steps (K = max(1, round(snapshot_every / dt))); sorted, each once.
///
/// row_due is a pure function of k. snapshot_due keeps a cursor: call it once per observed step with
/// increasing k (a step k never observed, e.g. a run started part-way, skips its snapshot); reset() rewinds
/// the cursor for a new run. Nothing allocates after construction.

#include <cstddef>
#include <vector>

namespace tentacle {

struct ScenarioSpec;
struct Model;

class RecordSchedule {
 public:
  RecordSchedule() = default;
  /// The schedule of `spec`'s output section over `model`'s steps (spec: the scenario `model` was compiled from).
  RecordSchedule(const ScenarioSpec& spec, const Model& model);

  /// Whether step k (the number of steps taken, Data::step) is a timeseries row.
  [[nodiscard]] bool row_due(long long k) const noexcept { return k % every_ == 0 || k == total_steps_; }
  /// Whether step k is a snapshot; advances the cursor past k. Call once per observed step, k increasing.
  [[nodiscard]] bool snapshot_due(long long k) noexcept;
  /// Rewinds the snapshot cursor (a new run from step 0).
  void reset() noexcept { next_ = 0; }

  [[nodiscard]] long long every() const noexcept { return every_; }             ///< row spacing, steps
  [[nodiscard]] const std::vector<long long>& snapshot_steps() const noexcept { return snaps_; }  ///< sorted

 private:
  long long every_ = 1;
  long long total_steps_ = 0;
  std::vector<long long> snaps_;
  std::size_t next_ = 0;
};

}  // namespace tentacle
