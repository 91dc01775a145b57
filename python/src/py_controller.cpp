#include "py_controller.hpp"

#include <algorithm>
#include <cmath>

#include "tentacle/core/diagnostics.hpp"
#include "views.hpp"

namespace tentacle::python {

namespace {

// The Python class tentacle.Readings is this struct (module.cpp binds it).
std::string shape_text(const py::handle& a) {
  std::string s = "(";
  const py::tuple shape = a.attr("shape");
  for (std::size_t i = 0; i < shape.size(); ++i) {
    if (i) s += ", ";
    s += std::to_string(shape[i].cast<long long>());
  }
  if (shape.size() == 1) s += ",";
  return s + ")";
}

}  // namespace

struct ReadingsView {
  py::object owner;  // keeps the memory of `r` alive
  const Readings* r = nullptr;
  py::tuple y, y_rate;
  py::array kappa_m, kappa_m_rate, film_kappa, film_kappa_rate;
};

py::object readings_view(const Readings& r, int n_channels, py::handle base) {
  auto v = std::make_unique<ReadingsView>();
  v->owner = py::reinterpret_borrow<py::object>(base);
  v->r = &r;
  py::tuple y(n_channels), yr(n_channels);
  for (int ch = 0; ch < n_channels; ++ch) {
    y[static_cast<std::size_t>(ch)] = readonly_view(r.y[static_cast<std::size_t>(ch)], base);
    yr[static_cast<std::size_t>(ch)] = readonly_view(r.y_rate[static_cast<std::size_t>(ch)], base);
  }
  v->y = y;
  v->y_rate = yr;
  v->kappa_m = readonly_view(r.kappa_m.data(), n_channels, base);
  v->kappa_m_rate = readonly_view(r.kappa_m_rate.data(), n_channels, base);
  v->film_kappa = readonly_view(r.film_kappa.data(), static_cast<py::ssize_t>(r.film_kappa.size()), base);
  v->film_kappa_rate =
      readonly_view(r.film_kappa_rate.data(), static_cast<py::ssize_t>(r.film_kappa_rate.size()), base);
  return py::cast(std::move(v));
}

void bind_readings(py::module_& m) {
  py::class_<ReadingsView>(m, "Readings", R"doc(What the sensors deliver: the only input a controller sees
(sensing/readings.hpp). Read-only views that keep their memory alive: data.readings looks into the data (live);
the object a controller gets is the same at every call, refreshed in place. Copy what you keep
(numpy.array(r.y[0])).

Attributes:
  t                float, s: the time of the reading
  y                tuple of n_channels arrays (n_sensors,), rad m: the angle network's readings y_i (4.1)
                   per channel (index 0 theta, 1 q)
  y_rate           tuple of n_channels arrays (n_sensors,), rad m/s: their rates
  kappa_m          array (n_channels,), rad/m: the tip curvature sensor's reading (4.4)
  kappa_m_rate     array (n_channels,), rad/(m s): its rate
  film_kappa       array (n_films,), rad/m: the chain's thick-film sensors, calibrated curvature per segment
  film_kappa_rate  array (n_films,), rad/(m s): their filtered backward-difference rates
)doc")
      .def_property_readonly("t", [](const ReadingsView& v) { return v.r->t; }, "time of the reading, s")
      .def_readonly("y", &ReadingsView::y, "tuple of n_channels arrays (n_sensors,), rad m: the angle network's readings (4.1)")
      .def_readonly("y_rate", &ReadingsView::y_rate, "tuple of n_channels arrays (n_sensors,), rad m/s")
      .def_readonly("kappa_m", &ReadingsView::kappa_m, "(n_channels,) rad/m: the tip curvature sensor (4.4)")
      .def_readonly("kappa_m_rate", &ReadingsView::kappa_m_rate, "(n_channels,) rad/(m s)")
      .def_readonly("film_kappa", &ReadingsView::film_kappa, "(n_films,) rad/m: the chain's thick-film sensors")
      .def_readonly("film_kappa_rate", &ReadingsView::film_kappa_rate, "(n_films,) rad/(m s): their filtered backward-difference rates")
      .def("__repr__", [](const ReadingsView& v) {
        return "<tentacle.Readings t=" + format_number(v.r->t) + " s, " + std::to_string(v.r->y[0].size()) +
               " angle sensors, " + std::to_string(v.r->film_kappa.size()) + " films>";
      });
}

PyController::PyController(py::object obj, int n_channels) : obj_(std::move(obj)), n_channels_(n_channels) {
  if (!py::hasattr(obj_, "compute"))
    throw py::type_error("controller: expected an object with compute(t, readings) (a tentacle.Controller), got " +
                         py::repr(obj_).cast<std::string>());
  method_ = obj_.attr("compute");
  if (py::hasattr(obj_, "name") && py::isinstance<py::str>(obj_.attr("name")))
    name_ = obj_.attr("name").cast<std::string>();
  if (name_.empty()) name_ = py::type::of(obj_).attr("__name__").cast<std::string>();
}

PyController::~PyController() {
  py::gil_scoped_acquire gil;
  readings_ = py::object();
  copy_owner_ = py::object();  // the copy lives on while a view of it does
  method_ = py::object();
  obj_ = py::object();
}

void PyController::compute(const Readings& r, Channels& tau) {
  py::gil_scoped_acquire gil;
  failure_.clear();
  const double nan = std::nan("");
  try {
    const bool same_shape = copy_ != nullptr && copy_->y[0].size() == r.y[0].size() &&
                            copy_->y[1].size() == r.y[1].size() && copy_->film_kappa.size() == r.film_kappa.size();
    if (!same_shape) {  // the first call (sizes are fixed by the model): allocate the copy and its views once
      auto* fresh = new Readings(r);
      copy_owner_ = py::capsule(fresh, [](void* p) { delete static_cast<Readings*>(p); });
      copy_ = fresh;
      readings_ = readings_view(*copy_, n_channels_, copy_owner_);
    } else {
      copy_->t = r.t;
      for (int ch = 0; ch < 2; ++ch) {
        copy_->y[ch] = r.y[ch];  // same sizes: no allocation, the views stay valid
        copy_->y_rate[ch] = r.y_rate[ch];
      }
      copy_->kappa_m = r.kappa_m;
      copy_->kappa_m_rate = r.kappa_m_rate;
      std::copy(r.film_kappa.begin(), r.film_kappa.end(), copy_->film_kappa.begin());
      std::copy(r.film_kappa_rate.begin(), r.film_kappa_rate.end(), copy_->film_kappa_rate.begin());
    }
    py::object out = method_(r.t, readings_);
    double v[2] = {0.0, 0.0};
    const std::string expected = n_channels_ == 1 ? "a number or shape (1,)" : "shape (2,)";
    const bool is_bool = PyBool_Check(out.ptr()) ||
                         (py::isinstance<py::array>(out) && out.attr("dtype").attr("kind").cast<std::string>() == "b");
    if (is_bool) {  // True is an int to Python, never a torque
      failure_ = "returned " + py::type::of(out).attr("__name__").cast<std::string>() + ", expected " + expected + " (N m)";
    } else if (PyFloat_Check(out.ptr()) || PyLong_Check(out.ptr())) {
      if (n_channels_ != 1) {
        failure_ = "returned a number, expected a sequence of 2 torques (theta, q) for a 3-D arm";
      } else {
        const double x = PyFloat_AsDouble(out.ptr());  // an int beyond a double: OverflowError, a failure below
        if (x == -1.0 && PyErr_Occurred()) throw py::error_already_set();
        v[0] = x;
      }
    } else {
      py::array_t<double, py::array::forcecast> a;
      try {
        a = py::array_t<double, py::array::forcecast>::ensure(out);
      } catch (...) {
      }
      PyErr_Clear();
      const bool scalar = a && a.ndim() == 0 && n_channels_ == 1;  // a NumPy scalar (numpy.int64(1), a 0-d array)
      if (!a || (!scalar && (a.ndim() != 1 || a.shape(0) != n_channels_))) {
        failure_ = "returned " + (a ? "shape " + shape_text(a) : py::type::of(out).attr("__name__").cast<std::string>()) +
                   ", expected " + expected + " (N m)";
      } else if (scalar) {
        v[0] = *a.data();
      } else {
        for (int ch = 0; ch < n_channels_; ++ch) v[ch] = a.at(ch);
      }
    }
    if (failure_.empty())
      for (int ch = 0; ch < n_channels_; ++ch)
        if (!std::isfinite(v[ch]))
          failure_ = "returned a non-finite torque (" + format_number(v[0]) +
                     (n_channels_ == 2 ? ", " + format_number(v[1]) : std::string()) + ")";
    if (!failure_.empty()) {
      tau = {nan, nan};
      return;
    }
    tau = {v[0], n_channels_ == 2 ? v[1] : 0.0};
    last_ = tau;
  } catch (py::error_already_set& e) {
    if (e.matches(PyExc_KeyboardInterrupt) && interrupt_ != nullptr) {
      interrupt_->take_error(std::move(e));
      tau = last_;  // held: the loop stops at the next step boundary
      return;
    }
    failure_ = std::string(py::type::of(e.value()).attr("__name__").cast<std::string>()) + ": " +
               py::str(e.value()).cast<std::string>();
    tau = {nan, nan};
  } catch (const std::exception& e) {  // a conversion pybind11 refused (cast_error): a failure, never a crash
    failure_ = std::string("the result could not be converted: ") + e.what();
    tau = {nan, nan};
  }
}

}  // namespace tentacle::python
