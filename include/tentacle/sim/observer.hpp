#pragma once
/// \file observer.hpp
/// What watches a run: the run loop (sim/run.hpp) calls every observer at the start, after every step and at
/// the end. Observers read Model and Data and decide themselves what to record (every step, every k-th, at
/// given times); they never change the run. The CSV/JSON writer of a run directory (io/run_writer.hpp) is one;
/// a live stream, a sweep worker collecting one number, or a Python callback are others.
///
/// Calls, in order, for one run:
///   on_start(m, d)           once, before the first step: d holds the state at t = 0 (first phase begun,
///                            sensors read once, d.warnings checked once);
///   on_step(m, d)            after every step that leaves a valid state (status kRunning, or kFinished after
///                            the last step); d.step is the number of steps taken, d.t the time. Not called
///                            after a step that failed (the data then hold a state that is not a result);
///   on_finish(m, d, summary) once, with the run's summary (sim/run.hpp), whatever the status.
/// The loop calls observers in the order given. on_step runs inside the step loop: an observer that wants the
/// loop to stay allocation-free allocates in on_start. An exception thrown by an observer leaves run() (the
/// loop does not catch it): a writer that cannot write stops the run.

namespace tentacle {

struct Model;
struct Data;
struct RunSummary;

class RunObserver {
 public:
  virtual ~RunObserver() = default;
  virtual void on_start(const Model& m, const Data& d) {
    (void)m;
    (void)d;
  }
  virtual void on_step(const Model& m, const Data& d) {
    (void)m;
    (void)d;
  }
  virtual void on_finish(const Model& m, const Data& d, const RunSummary& summary) {
    (void)m;
    (void)d;
    (void)summary;
  }
};

}  // namespace tentacle
