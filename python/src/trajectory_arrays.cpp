#include "trajectory_arrays.hpp"

#include <pybind11/numpy.h>

#include <cstdint>
#include <limits>

namespace py = pybind11;

namespace kestrel::python {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

py::array_t<double> Matrix(std::size_t n, std::size_t k) {
  return py::array_t<double>({static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(k)});
}

template <typename Get>
py::array_t<double> Columns(const std::vector<RecordedState>& states, std::size_t k, Get get) {
  py::array_t<double> a = Matrix(states.size(), k);
  auto m = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < states.size(); ++i)
    for (std::size_t j = 0; j < k; ++j) m(i, j) = get(states[i], j);
  return a;
}

}  // namespace

py::dict TrajectoryArrays(const std::vector<RecordedState>& states) {
  const std::size_t n = states.size();
  py::array_t<std::int64_t> t_ns(static_cast<py::ssize_t>(n));
  py::array_t<double> t(static_cast<py::ssize_t>(n));
  auto tn = t_ns.mutable_unchecked<1>();
  auto ts = t.mutable_unchecked<1>();
  bool any_sigma = false;
  long cov_dim = 0;
  for (std::size_t i = 0; i < n; ++i) {
    tn(i) = states[i].stamp;
    ts(i) = ToSeconds(states[i].stamp);
    any_sigma = any_sigma || states[i].sigma.has_value();
    if (states[i].pose_cov.rows() > 0) cov_dim = states[i].pose_cov.rows();
  }
  py::dict d;
  d["t_ns"] = t_ns;
  d["t"] = t;
  d["position"] = Columns(states, 3, [](const RecordedState& s, std::size_t j) { return s.x.p_W[j]; });
  d["quaternion"] = Columns(states, 4, [](const RecordedState& s, std::size_t j) { return s.x.q_WB.coeffs()[j]; });
  d["velocity"] = Columns(states, 3, [](const RecordedState& s, std::size_t j) { return s.x.v_W[j]; });
  d["accel_bias"] = Columns(states, 3, [](const RecordedState& s, std::size_t j) { return s.x.ba[j]; });
  d["gyro_bias"] = Columns(states, 3, [](const RecordedState& s, std::size_t j) { return s.x.bg[j]; });
  d["sigma"] = py::none();
  if (any_sigma)
    d["sigma"] = Columns(states, NavState::kTangentDim,
                         [](const RecordedState& s, std::size_t j) { return s.sigma ? (*s.sigma)[j] : kNaN; });
  d["pose_covariance"] = py::none();
  if (cov_dim > 0) {
    const auto k = static_cast<py::ssize_t>(cov_dim);
    py::array_t<double> c({static_cast<py::ssize_t>(n), k, k});
    auto m = c.mutable_unchecked<3>();
    for (std::size_t i = 0; i < n; ++i)
      for (py::ssize_t r = 0; r < k; ++r)
        for (py::ssize_t q = 0; q < k; ++q)
          m(i, r, q) = states[i].pose_cov.rows() == cov_dim ? states[i].pose_cov(r, q) : kNaN;
    d["pose_covariance"] = c;
  }
  return d;
}

}  // namespace kestrel::python
