// bind_rodrigues.cpp - modified Rodrigues parameters and Gibbs vectors
// (eigrot/rodrigues.hpp).
#include "batching.hpp"
#include "eigrot/batch/rodrigues.hpp"

namespace eigrot_py {

namespace {
using eigrot::BatchStatus;
using eigrot::index_t;
namespace kb = eigrot::batch;

constexpr const char* kZeroQ = "zero-norm quaternion in argument 'q' (it is no rotation)";

py::object quat_to_mrp(py::handle q, py::handle out) {
  Batch<1> b("quat_to_mrp", {{{q, "q", {4}}}});
  return b.run(out, {3}, kZeroQ, [](auto* o, const auto& in, const auto&, index_t n) {
    return kb::quat_to_mrp(in[0], o, n);
  });
}

py::object mrp_to_quat(py::handle p, py::handle out) {
  Batch<1> b("mrp_to_quat", {{{p, "mrp", {3}}}});
  return b.run(out, {4}, "", [](auto* o, const auto& in, const auto&, index_t n) {
    kb::mrp_to_quat(in[0], o, n);
    return BatchStatus{};
  });
}

py::object mrp_to_matrix(py::handle p, py::handle out) {
  Batch<1> b("mrp_to_matrix", {{{p, "mrp", {3}}}});
  return b.run(out, {3, 3}, "", [](auto* o, const auto& in, const auto&, index_t n) {
    kb::mrp_to_matrix(in[0], o, n);
    return BatchStatus{};
  });
}

py::object matrix_to_mrp(py::handle M, py::handle check_arg, py::handle out) {
  const bool check = flag_arg(check_arg, "matrix_to_mrp", "check");
  Batch<1> b("matrix_to_mrp", {{{M, "M", {3, 3}}}});
  return b.run(out, {3}, kNotRotation, [check](auto* o, const auto& in, const auto&, index_t n) {
    return kb::matrix_to_mrp(in[0], o, n, check);
  });
}

py::object quat_to_gibbs(py::handle q, py::handle out) {
  Batch<1> b("quat_to_gibbs", {{{q, "q", {4}}}});
  return b.run(out, {3}, kZeroQ, [](auto* o, const auto& in, const auto&, index_t n) {
    return kb::quat_to_gibbs(in[0], o, n);
  });
}

py::object gibbs_to_quat(py::handle g, py::handle out) {
  Batch<1> b("gibbs_to_quat", {{{g, "gibbs", {3}}}});
  return b.run(out, {4}, "", [](auto* o, const auto& in, const auto&, index_t n) {
    kb::gibbs_to_quat(in[0], o, n);
    return BatchStatus{};
  });
}

py::object gibbs_to_matrix(py::handle g, py::handle out) {
  Batch<1> b("gibbs_to_matrix", {{{g, "gibbs", {3}}}});
  return b.run(out, {3, 3}, "", [](auto* o, const auto& in, const auto&, index_t n) {
    kb::gibbs_to_matrix(in[0], o, n);
    return BatchStatus{};
  });
}

py::object matrix_to_gibbs(py::handle M, py::handle check_arg, py::handle out) {
  const bool check = flag_arg(check_arg, "matrix_to_gibbs", "check");
  Batch<1> b("matrix_to_gibbs", {{{M, "M", {3, 3}}}});
  return b.run(out, {3}, kNotRotation, [check](auto* o, const auto& in, const auto&, index_t n) {
    return kb::matrix_to_gibbs(in[0], o, n, check);
  });
}

}  // namespace

void bind_rodrigues(py::module_& m) {
  using py::arg;
  const auto none = py::none();
  m.def("quat_to_mrp", &quat_to_mrp, arg("q"), arg("out") = none);
  m.def("mrp_to_quat", &mrp_to_quat, arg("mrp"), arg("out") = none);
  m.def("mrp_to_matrix", &mrp_to_matrix, arg("mrp"), arg("out") = none);
  m.def("matrix_to_mrp", &matrix_to_mrp, arg("M"), arg("check") = true, arg("out") = none);
  m.def("quat_to_gibbs", &quat_to_gibbs, arg("q"), arg("out") = none);
  m.def("gibbs_to_quat", &gibbs_to_quat, arg("gibbs"), arg("out") = none);
  m.def("gibbs_to_matrix", &gibbs_to_matrix, arg("gibbs"), arg("out") = none);
  m.def("matrix_to_gibbs", &matrix_to_gibbs, arg("M"), arg("check") = true, arg("out") = none);
}

}  // namespace eigrot_py
