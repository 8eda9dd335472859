// bind_euler.cpp - Euler angles (12 sequences) and omega-phi-kappa.
//
// Conversions to angles return (angles, n_gimbal, first_gimbal_index): the
// Python wrappers turn the count of rotations inside the gimbal-lock band into
// a warning, an error or nothing (gimbal="warn" / "raise" / "ignore").
#include <string>
#include <type_traits>

#include "angles.hpp"
#include "batching.hpp"
#include "eigrot/batch/euler.hpp"
#include "eigrot/euler.hpp"

namespace eigrot_py {

namespace {
using eigrot::BatchStatus;
using eigrot::EulerSequence;
using eigrot::index_t;
namespace kb = eigrot::batch;

constexpr const char* kZeroQ = "zero-norm quaternion in argument 'q' (it is no rotation)";
py::object euler_to_matrix(py::handle angles, py::handle seq, py::handle passive_arg,
                           py::handle out) {
  const bool passive = flag_arg(passive_arg, "euler_to_matrix", "passive");
  const EulerSequence q = parse_seq("euler_to_matrix", seq);
  Batch<1> b("euler_to_matrix", {{{angles, "angles", {3}}}});
  return b.run(out, {3, 3}, "", [q, passive](auto* o, const auto& in, const auto&, index_t n) {
    kb::euler_to_matrix(in[0], o, n, q, passive);
    return BatchStatus{};
  });
}

py::object euler_to_quat(py::handle angles, py::handle seq, py::handle passive_arg,
                         py::handle out) {
  const bool passive = flag_arg(passive_arg, "euler_to_quat", "passive");
  const EulerSequence q = parse_seq("euler_to_quat", seq);
  Batch<1> b("euler_to_quat", {{{angles, "angles", {3}}}});
  return b.run(out, {4}, "", [q, passive](auto* o, const auto& in, const auto&, index_t n) {
    kb::euler_to_quat(in[0], o, n, q, passive);
    return BatchStatus{};
  });
}

py::tuple matrix_to_euler(py::handle M, py::handle seq, py::handle passive_arg,
                          py::handle check_arg, double atol, py::handle out) {
  const bool passive = flag_arg(passive_arg, "matrix_to_euler", "passive");
  const bool check = flag_arg(check_arg, "matrix_to_euler", "check");
  const EulerSequence q = parse_seq("matrix_to_euler", seq);
  Batch<1> b("matrix_to_euler", {{{M, "M", {3, 3}}}});
  BatchStatus g;
  py::object r = b.run(out, {3}, kNotRotation,
                       [&g, q, passive, check, atol](auto* o, const auto& in, const auto&,
                                                     index_t n) {
                         using T = scalar_of<decltype(in[0])>;
                         return kb::matrix_to_euler(in[0], o, n, q, passive, check,
                                                    static_cast<T>(atol), g);
                       });
  return with_gimbal(b, std::move(r), g);
}

py::tuple quat_to_euler(py::handle qa, py::handle seq, py::handle passive_arg, double atol,
                        py::handle out) {
  const bool passive = flag_arg(passive_arg, "quat_to_euler", "passive");
  const EulerSequence q = parse_seq("quat_to_euler", seq);
  Batch<1> b("quat_to_euler", {{{qa, "q", {4}}}});
  BatchStatus g;
  py::object r = b.run(out, {3}, kZeroQ,
                       [&g, q, passive, atol](auto* o, const auto& in, const auto&, index_t n) {
                         using T = scalar_of<decltype(in[0])>;
                         return kb::quat_to_euler(in[0], o, n, q, passive, static_cast<T>(atol),
                                                  g);
                       });
  return with_gimbal(b, std::move(r), g);
}

py::object is_gimbal_lock(py::handle M, py::handle seq, py::handle passive_arg, double atol,
                          py::handle out) {
  const bool passive = flag_arg(passive_arg, "is_gimbal_lock", "passive");
  const EulerSequence q = parse_seq("is_gimbal_lock", seq);
  if (!(atol >= 0.0))
    throw py::value_error("is_gimbal_lock: argument 'atol' must be >= 0, got " +
                          std::string(py::repr(py::float_(atol))));
  Batch<1> b("is_gimbal_lock", {{{M, "M", {3, 3}}}});
  return b.run_bool(out, {}, [q, passive, atol](bool* o, const auto& in, const auto&, index_t n) {
    using T = scalar_of<decltype(in[0])>;
    kb::is_gimbal_lock(in[0], o, n, q, passive, static_cast<T>(atol));
  });
}

py::object opk_to_matrix(py::handle opk, py::handle out) {
  Batch<1> b("opk_to_matrix", {{{opk, "opk", {3}}}});
  return b.run(out, {3, 3}, "", [](auto* o, const auto& in, const auto&, index_t n) {
    kb::opk_to_matrix(in[0], o, n);
    return BatchStatus{};
  });
}

py::object opk_to_quat(py::handle opk, py::handle out) {
  Batch<1> b("opk_to_quat", {{{opk, "opk", {3}}}});
  return b.run(out, {4}, "", [](auto* o, const auto& in, const auto&, index_t n) {
    kb::opk_to_quat(in[0], o, n);
    return BatchStatus{};
  });
}

py::tuple matrix_to_opk(py::handle M, py::handle check_arg, double atol, py::handle out) {
  const bool check = flag_arg(check_arg, "matrix_to_opk", "check");
  Batch<1> b("matrix_to_opk", {{{M, "M", {3, 3}}}});
  BatchStatus g;
  py::object r = b.run(out, {3}, kNotRotation,
                       [&g, check, atol](auto* o, const auto& in, const auto&, index_t n) {
                         using T = scalar_of<decltype(in[0])>;
                         return kb::matrix_to_opk(in[0], o, n, check, static_cast<T>(atol), g);
                       });
  return with_gimbal(b, std::move(r), g);
}

py::tuple quat_to_opk(py::handle qa, double atol, py::handle out) {
  Batch<1> b("quat_to_opk", {{{qa, "q", {4}}}});
  BatchStatus g;
  py::object r =
      b.run(out, {3}, kZeroQ, [&g, atol](auto* o, const auto& in, const auto&, index_t n) {
        using T = scalar_of<decltype(in[0])>;
        return kb::quat_to_opk(in[0], o, n, static_cast<T>(atol), g);
      });
  return with_gimbal(b, std::move(r), g);
}

}  // namespace

void bind_euler(py::module_& m) {
  using py::arg;
  const auto none = py::none();
  m.def("euler_to_matrix", &euler_to_matrix, arg("angles"), arg("seq"), arg("passive") = false,
        arg("out") = none);
  m.def("euler_to_quat", &euler_to_quat, arg("angles"), arg("seq"), arg("passive") = false,
        arg("out") = none);
  m.def("matrix_to_euler", &matrix_to_euler, arg("M"), arg("seq"), arg("passive") = false,
        arg("check") = true, arg("atol") = eigrot::gimbal_atol<double>, arg("out") = none);
  m.def("quat_to_euler", &quat_to_euler, arg("q"), arg("seq"), arg("passive") = false,
        arg("atol") = eigrot::gimbal_atol<double>, arg("out") = none);
  m.def("is_gimbal_lock", &is_gimbal_lock, arg("M"), arg("seq"), arg("passive") = false,
        arg("atol") = eigrot::gimbal_atol<double>, arg("out") = none);
  m.def("opk_to_matrix", &opk_to_matrix, arg("opk"), arg("out") = none);
  m.def("opk_to_quat", &opk_to_quat, arg("opk"), arg("out") = none);
  m.def("matrix_to_opk", &matrix_to_opk, arg("M"), arg("check") = true,
        arg("atol") = eigrot::gimbal_atol<double>, arg("out") = none);
  m.def("quat_to_opk", &quat_to_opk, arg("q"), arg("atol") = eigrot::gimbal_atol<double>,
        arg("out") = none);
  m.attr("GIMBAL_ATOL") = eigrot::gimbal_atol<double>;
}

}  // namespace eigrot_py
