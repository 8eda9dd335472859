// bind_matrix.cpp - elementary matrices, is_rotation_matrix, orthonormalize, and
// Rotation.from_matrix's matrix_to_quat_if_rotation.
#include <algorithm>
#include <string>
#include <type_traits>

#include "batching.hpp"
#include "eigrot/batch/matrix.hpp"
#include "eigrot/batch/quaternion.hpp"

namespace eigrot_py {

namespace {
using eigrot::BatchStatus;
using eigrot::index_t;
namespace kb = eigrot::batch;

eigrot::Axis parse_axis(const char* fn, py::handle axis) {
  if (py::isinstance<py::str>(axis)) {
    const std::string s = py::str(axis);
    if (s == "x" || s == "X") return eigrot::Axis::x;
    if (s == "y" || s == "Y") return eigrot::Axis::y;
    if (s == "z" || s == "Z") return eigrot::Axis::z;
    throw py::value_error(std::string(fn) + ": argument 'axis' must be 'x', 'y' or 'z', got '" +
                          s + "'");
  }
  throw py::value_error(std::string(fn) + ": argument 'axis' must be 'x', 'y' or 'z', got " +
                        std::string(py::repr(axis)));
}

py::object elementary_matrix(py::handle axis, py::handle angle, py::handle passive_arg,
                             py::handle out) {
  const bool passive = flag_arg(passive_arg, "elementary_matrix", "passive");
  const eigrot::Axis a = parse_axis("elementary_matrix", axis);
  Batch<1> b("elementary_matrix", {{{angle, "angle", {}}}});
  return b.run(out, {3, 3}, "", [a, passive](auto* o, const auto& in, const auto&, index_t n) {
    kb::elementary_matrix(a, in[0], o, n, passive);
    return BatchStatus{};
  });
}

py::object is_rotation_matrix(py::handle M, double atol, py::handle out) {
  if (!(atol >= 0.0))
    throw py::value_error("is_rotation_matrix: argument 'atol' must be >= 0, got " +
                          std::to_string(atol));
  Batch<1> b("is_rotation_matrix", {{{M, "M", {3, 3}}}});
  return b.run_bool(out, {}, [atol](bool* o, const auto& in, const auto&, index_t n) {
    using T = std::remove_const_t<std::remove_pointer_t<std::decay_t<decltype(in[0])>>>;
    kb::is_rotation_matrix(in[0], o, n, static_cast<T>(atol));
  });
}

py::object orthonormalize(py::handle M, py::handle out) {
  Batch<1> b("orthonormalize", {{{M, "M", {3, 3}}}});
  return b.run(out, {3, 3}, "", [](auto* o, const auto& in, const auto&, index_t n) {
    kb::orthonormalize(in[0], o, n);
    return BatchStatus{};
  });
}

/// Rotation.from_matrix in one call: the quaternions of M (matrix_to_quat,
/// check=False) when every matrix is a rotation to atol (is_rotation_matrix;
/// atol64 for float64 input, atol32 for float32), else None: the caller then
/// replaces the others by their nearest rotations (scipy's answer).
py::object matrix_to_quat_if_rotation(py::handle M, double atol64, double atol32) {
  Batch<1> b("Rotation.from_matrix", {{{M, "matrix", {3, 3}}}});
  bool all_rotations = true;
  py::object q = b.run(py::none(), {4}, "",
                       [&all_rotations, atol64, atol32](auto* o, const auto& in, const auto&,
                                                        index_t n) {
    using T = std::remove_pointer_t<decltype(o)>;
    const T atol = static_cast<T>(std::is_same_v<T, float> ? atol32 : atol64);
    constexpr index_t C = 256;  // the test's results, a chunk at a time
    for (index_t i0 = 0; i0 < n && all_rotations; i0 += C) {
      bool ok[C];
      const index_t c = std::min(C, n - i0);
      kb::is_rotation_matrix(in[0] + 9 * i0, ok, c, atol);
      for (index_t j = 0; j < c; ++j) all_rotations &= ok[j];
    }
    if (all_rotations) kb::matrix_to_quat(in[0], o, n, false);
    return BatchStatus{};
  });
  if (!all_rotations) return py::none();
  return q;
}

}  // namespace

void bind_matrix(py::module_& m) {
  using py::arg;
  const auto none = py::none();
  m.def("elementary_matrix", &elementary_matrix, arg("axis"), arg("angle"),
        arg("passive") = false, arg("out") = none);
  m.def("is_rotation_matrix", &is_rotation_matrix, arg("M"), arg("atol"), arg("out") = none);
  m.def("orthonormalize", &orthonormalize, arg("M"), arg("out") = none);
  m.def("matrix_to_quat_if_rotation", &matrix_to_quat_if_rotation, arg("M"), arg("atol64"),
        arg("atol32"));
}

}  // namespace eigrot_py
