#pragma once
// Read-only NumPy views of memory owned by a C++ object that `base` keeps alive (no copy).
#include <pybind11/numpy.h>

#include <Eigen/Core>
#include <vector>

namespace tentacle::python {

namespace py = pybind11;

/// A read-only float64 view: shape and strides (in bytes) over ptr, owned by base.
inline py::array readonly_view(const double* ptr, std::vector<py::ssize_t> shape, std::vector<py::ssize_t> strides,
                               py::handle base) {
  py::array a(py::dtype::of<double>(), std::move(shape), std::move(strides), ptr, base);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}
inline py::array readonly_view(const double* ptr, py::ssize_t n, py::handle base) {
  return readonly_view(ptr, {n}, {static_cast<py::ssize_t>(sizeof(double))}, base);
}
inline py::array readonly_view(const Eigen::VectorXd& v, py::handle base) {
  return readonly_view(v.data(), static_cast<py::ssize_t>(v.size()), base);
}

}  // namespace tentacle::python
