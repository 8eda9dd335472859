// bind_axis_angle.cpp - axis-angle and rotation-vector conversions.
#include "batching.hpp"
#include "eigrot/batch/axis_angle.hpp"

namespace eigrot_py {

namespace {
using eigrot::BatchStatus;
using eigrot::index_t;
namespace kb = eigrot::batch;

constexpr const char* kZeroAxis =
    "zero axis with a non-zero angle in arguments 'axis'/'angle' (the axis has no direction)";
constexpr const char* kZeroQ = "zero-norm quaternion in argument 'q' (it is no rotation)";

py::object axis_angle_to_matrix(py::handle axis, py::handle angle, py::handle out) {
  Batch<2> b("axis_angle_to_matrix", {{{axis, "axis", {3}}, {angle, "angle", {}}}});
  return b.run(out, {3, 3}, kZeroAxis, [](auto* o, const auto& in, const auto& st, index_t n) {
    return kb::axis_angle_to_matrix(in[0], st[0], in[1], st[1], o, n);
  });
}

py::object axis_angle_to_quat(py::handle axis, py::handle angle, py::handle out) {
  Batch<2> b("axis_angle_to_quat", {{{axis, "axis", {3}}, {angle, "angle", {}}}});
  return b.run(out, {4}, kZeroAxis, [](auto* o, const auto& in, const auto& st, index_t n) {
    return kb::axis_angle_to_quat(in[0], st[0], in[1], st[1], o, n);
  });
}

py::tuple matrix_to_axis_angle(py::handle M, py::handle check_arg) {
  const bool check = flag_arg(check_arg, "matrix_to_axis_angle", "check");
  Batch<1> b("matrix_to_axis_angle", {{{M, "M", {3, 3}}}});
  return b.run2({3}, {}, kNotRotation,
                [check](auto* o1, auto* o2, const auto& in, const auto&, index_t n) {
                  return kb::matrix_to_axis_angle(in[0], o1, o2, n, check);
                });
}

py::tuple quat_to_axis_angle(py::handle q) {
  Batch<1> b("quat_to_axis_angle", {{{q, "q", {4}}}});
  return b.run2({3}, {}, kZeroQ, [](auto* o1, auto* o2, const auto& in, const auto&, index_t n) {
    return kb::quat_to_axis_angle(in[0], o1, o2, n);
  });
}

py::object rotvec_to_matrix(py::handle r, py::handle out) {
  Batch<1> b("rotvec_to_matrix", {{{r, "rotvec", {3}}}});
  return b.run(out, {3, 3}, "", [](auto* o, const auto& in, const auto&, index_t n) {
    kb::rotvec_to_matrix(in[0], o, n);
    return BatchStatus{};
  });
}

py::object rotvec_to_quat(py::handle r, py::handle out) {
  Batch<1> b("rotvec_to_quat", {{{r, "rotvec", {3}}}});
  return b.run(out, {4}, "", [](auto* o, const auto& in, const auto&, index_t n) {
    kb::rotvec_to_quat(in[0], o, n);
    return BatchStatus{};
  });
}

py::object matrix_to_rotvec(py::handle M, py::handle check_arg, py::handle out) {
  const bool check = flag_arg(check_arg, "matrix_to_rotvec", "check");
  Batch<1> b("matrix_to_rotvec", {{{M, "M", {3, 3}}}});
  return b.run(out, {3}, kNotRotation, [check](auto* o, const auto& in, const auto&, index_t n) {
    return kb::matrix_to_rotvec(in[0], o, n, check);
  });
}

py::object quat_to_rotvec(py::handle q, py::handle out) {
  Batch<1> b("quat_to_rotvec", {{{q, "q", {4}}}});
  return b.run(out, {3}, kZeroQ, [](auto* o, const auto& in, const auto&, index_t n) {
    return kb::quat_to_rotvec(in[0], o, n);
  });
}

}  // namespace

void bind_axis_angle(py::module_& m) {
  using py::arg;
  const auto none = py::none();
  m.def("axis_angle_to_matrix", &axis_angle_to_matrix, arg("axis"), arg("angle"),
        arg("out") = none);
  m.def("axis_angle_to_quat", &axis_angle_to_quat, arg("axis"), arg("angle"), arg("out") = none);
  m.def("matrix_to_axis_angle", &matrix_to_axis_angle, arg("M"), arg("check") = true);
  m.def("quat_to_axis_angle", &quat_to_axis_angle, arg("q"));
  m.def("rotvec_to_matrix", &rotvec_to_matrix, arg("rotvec"), arg("out") = none);
  m.def("rotvec_to_quat", &rotvec_to_quat, arg("rotvec"), arg("out") = none);
  m.def("matrix_to_rotvec", &matrix_to_rotvec, arg("M"), arg("check") = true, arg("out") = none);
  m.def("quat_to_rotvec", &quat_to_rotvec, arg("q"), arg("out") = none);
}

}  // namespace eigrot_py
