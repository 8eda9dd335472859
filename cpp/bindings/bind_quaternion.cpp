// bind_quaternion.cpp - quaternion algebra, quaternion <-> matrix, layouts.
#include "batching.hpp"
#include "eigrot/batch/quaternion.hpp"

namespace eigrot_py {

namespace {
using eigrot::BatchStatus;
using eigrot::index_t;
namespace kb = eigrot::batch;

constexpr const char* kZeroQ = "zero-norm quaternion in argument 'q' (it is no rotation)";

py::object quat_multiply(py::handle p, py::handle q, py::handle out) {
  Batch<2> b("quat_multiply", {{{p, "p", {4}}, {q, "q", {4}}}});
  return b.run(out, {4}, "", [](auto* o, const auto& in, const auto& st, index_t n) {
    kb::quat_multiply(in[0], st[0], in[1], st[1], o, n);
    return BatchStatus{};
  });
}

py::object quat_conjugate(py::handle q, py::handle out) {
  Batch<1> b("quat_conjugate", {{{q, "q", {4}}}});
  return b.run(out, {4}, "", [](auto* o, const auto& in, const auto&, index_t n) {
    kb::quat_conjugate(in[0], o, n);
    return BatchStatus{};
  });
}

py::object quat_inverse(py::handle q, py::handle out) {
  Batch<1> b("quat_inverse", {{{q, "q", {4}}}});
  return b.run(out, {4}, "zero-norm quaternion in argument 'q' (it has no inverse)",
               [](auto* o, const auto& in, const auto&, index_t n) {
                 return kb::quat_inverse(in[0], o, n);
               });
}

py::object quat_norm(py::handle q, py::handle out) {
  Batch<1> b("quat_norm", {{{q, "q", {4}}}});
  return b.run(out, {}, "", [](auto* o, const auto& in, const auto&, index_t n) {
    kb::quat_norm(in[0], o, n);
    return BatchStatus{};
  });
}

py::object quat_normalize(py::handle q, py::handle out) {
  Batch<1> b("quat_normalize", {{{q, "q", {4}}}});
  return b.run(out, {4}, "zero-norm quaternion in argument 'q' (it has no direction)",
               [](auto* o, const auto& in, const auto&, index_t n) {
                 return kb::quat_normalize(in[0], o, n);
               });
}

py::object quat_dot(py::handle p, py::handle q, py::handle out) {
  Batch<2> b("quat_dot", {{{p, "p", {4}}, {q, "q", {4}}}});
  return b.run(out, {}, "", [](auto* o, const auto& in, const auto& st, index_t n) {
    kb::quat_dot(in[0], st[0], in[1], st[1], o, n);
    return BatchStatus{};
  });
}

py::object quat_rotate(py::handle q, py::handle v, py::handle out) {
  Batch<2> b("quat_rotate", {{{q, "q", {4}}, {v, "v", {3}}}});
  return b.run(out, {3}, kZeroQ, [](auto* o, const auto& in, const auto& st, index_t n) {
    return kb::quat_rotate(in[0], st[0], in[1], st[1], o, n);
  });
}

py::object quat_to_matrix(py::handle q, py::handle out) {
  Batch<1> b("quat_to_matrix", {{{q, "q", {4}}}});
  return b.run(out, {3, 3}, kZeroQ, [](auto* o, const auto& in, const auto&, index_t n) {
    return kb::quat_to_matrix(in[0], o, n);
  });
}

py::object matrix_to_quat(py::handle M, py::handle check_arg, py::handle out) {
  const bool check = flag_arg(check_arg, "matrix_to_quat", "check");
  Batch<1> b("matrix_to_quat", {{{M, "M", {3, 3}}}});
  return b.run(out, {4}, kNotRotation,
               [check](auto* o, const auto& in, const auto&, index_t n) {
                 return kb::matrix_to_quat(in[0], o, n, check);
               });
}

py::object wxyz_to_xyzw(py::handle q, py::handle out) {
  Batch<1> b("wxyz_to_xyzw", {{{q, "q", {4}}}});
  return b.run(out, {4}, "", [](auto* o, const auto& in, const auto&, index_t n) {
    kb::wxyz_to_xyzw(in[0], o, n);
    return BatchStatus{};
  });
}

py::object xyzw_to_wxyz(py::handle q, py::handle out) {
  Batch<1> b("xyzw_to_wxyz", {{{q, "q", {4}}}});
  return b.run(out, {4}, "", [](auto* o, const auto& in, const auto&, index_t n) {
    kb::xyzw_to_wxyz(in[0], o, n);
    return BatchStatus{};
  });
}

}  // namespace

void bind_quaternion(py::module_& m) {
  using py::arg;
  const auto none = py::none();
  m.def("quat_multiply", &quat_multiply, arg("p"), arg("q"), arg("out") = none);
  m.def("quat_conjugate", &quat_conjugate, arg("q"), arg("out") = none);
  m.def("quat_inverse", &quat_inverse, arg("q"), arg("out") = none);
  m.def("quat_norm", &quat_norm, arg("q"), arg("out") = none);
  m.def("quat_normalize", &quat_normalize, arg("q"), arg("out") = none);
  m.def("quat_dot", &quat_dot, arg("p"), arg("q"), arg("out") = none);
  m.def("quat_rotate", &quat_rotate, arg("q"), arg("v"), arg("out") = none);
  m.def("quat_to_matrix", &quat_to_matrix, arg("q"), arg("out") = none);
  m.def("matrix_to_quat", &matrix_to_quat, arg("M"), arg("check") = true, arg("out") = none);
  m.def("wxyz_to_xyzw", &wxyz_to_xyzw, arg("q"), arg("out") = none);
  m.def("xyzw_to_wxyz", &xyzw_to_wxyz, arg("q"), arg("out") = none);
}

}  // namespace eigrot_py
