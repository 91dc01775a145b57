#pragma once
// A Python object as a tentacle::Controller (control/controller.hpp): the seam through which a law written in
// Python runs on the readings, on either plant, offline and (later) on the rig runtime.
//
// compute(r, tau) takes the GIL, hands the object `compute(t, readings)` a tentacle.Readings over `r` (read-only
// views, valid during the call) and reads back the torque: a number (2-D arms) or a sequence/array of
// n_channels numbers, N m. What goes wrong is a failure (Controller::failure(): the run stops with status
// controller_failed naming it and the time): an exception ("ZeroDivisionError: division by zero"), a result
// of the wrong type or shape (expected vs got), a non-finite value. A KeyboardInterrupt (Ctrl-C) inside the
// call is not a failure: it asks the run to stop (RunInterrupt) and the torque is held.
#include <atomic>
#include <memory>
#include <string>

#include "bindings.hpp"
#include "tentacle/control/controller.hpp"

namespace tentacle::python {

/// What a run shares with its Python callbacks: a stop flag for the loop (RunControl::stop) and the Python
/// exception (KeyboardInterrupt, an observer's error) to raise once the run has ended cleanly.
struct RunInterrupt {
  std::atomic<bool> stop{false};
  std::unique_ptr<py::error_already_set> pending;  ///< set with the GIL held
  /// Stores the current Python error (the GIL held) and asks the loop to stop. The first error wins.
  void take_error(py::error_already_set&& e) {
    if (!pending) pending = std::make_unique<py::error_already_set>(std::move(e));
    stop.store(true);
  }
  /// Raises the stored error, if any (the GIL held).
  void rethrow() {
    if (pending) {
      auto e = std::move(pending);
      e->restore();
      throw py::error_already_set();
    }
  }
};

class PyController final : public Controller {
 public:
  /// obj: a tentacle.Controller (any object with compute(t, readings)); n_channels: 1 (2-D) or 2 (3-D).
  PyController(py::object obj, int n_channels);
  ~PyController() override;
  void compute(const Readings& r, Channels& tau) override;
  bool linear_law(LinearLaw&) const override { return false; }
  [[nodiscard]] std::string_view name() const override { return name_; }
  [[nodiscard]] std::string_view failure() const override { return failure_; }
  [[nodiscard]] const py::object& object() const { return obj_; }
  /// The run the calls belong to (null: none; a KeyboardInterrupt then counts as a failure).
  void set_interrupt(RunInterrupt* ri) { interrupt_ = ri; }

 private:
  py::object obj_, method_, readings_;
  // the readings handed to Python: the adapter's own copy (views of the caller's Readings could outlive them),
  // owned by a capsule that every view keeps alive; refreshed in place at each call (no allocation)
  Readings* copy_ = nullptr;
  py::object copy_owner_;
  std::string name_, failure_;
  int n_channels_;
  Channels last_{0.0, 0.0};
  RunInterrupt* interrupt_ = nullptr;
};

/// A tentacle.Readings over `r` (read-only views owned by `base`): t, y and y_rate (tuples of n_channels arrays
/// of n_sensors), kappa_m and kappa_m_rate (n_channels), film_kappa and film_kappa_rate (n_films).
py::object readings_view(const Readings& r, int n_channels, py::handle base);

}  // namespace tentacle::python
