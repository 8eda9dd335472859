// bind_derivatives.cpp - so(3) hat / vee and Jacobians, Euler and
// omega-phi-kappa Jacobians, quaternion Jacobians, Euler rates, quaternion
// rates and their integration (eigrot/so3.hpp, eigrot/derivatives.hpp).
//
// `space` selects the space frame (Python: frame="space"; the Python layer
// checks the string). euler_rates returns (rates, n_gimbal, first_index) like
// the conversions to angles in bind_euler.cpp; the Python wrapper applies
// gimbal="warn" / "raise" / "ignore".
#include <string>
#include <type_traits>

#include "angles.hpp"
#include "batching.hpp"
#include "eigrot/batch/derivatives.hpp"
#include "eigrot/batch/so3.hpp"

namespace eigrot_py {

namespace {
using eigrot::BatchStatus;
using eigrot::EulerSequence;
using eigrot::Frame;
using eigrot::index_t;
using eigrot::So3Jacobian;
namespace kb = eigrot::batch;

constexpr const char* kZeroQ = "zero-norm quaternion in argument 'q' (it is no rotation)";
Frame frame_of(bool space) { return space ? Frame::space : Frame::body; }

py::object so3_hat(py::handle v, py::handle out) {
  Batch<1> b("so3_hat", {{{v, "v", {3}}}});
  return b.run(out, {3, 3}, "", [](auto* o, const auto& in, const auto&, index_t n) {
    kb::so3_hat(in[0], o, n);
    return BatchStatus{};
  });
}

py::object so3_vee(py::handle S, py::handle out) {
  Batch<1> b("so3_vee", {{{S, "S", {3, 3}}}});
  return b.run(out, {3}, "", [](auto* o, const auto& in, const auto&, index_t n) {
    kb::so3_vee(in[0], o, n);
    return BatchStatus{};
  });
}

py::object so3_jacobian(const char* fn, So3Jacobian which, py::handle r, py::handle out) {
  Batch<1> b(fn, {{{r, "r", {3}}}});
  return b.run(out, {3, 3}, "", [which](auto* o, const auto& in, const auto&, index_t n) {
    kb::so3_jacobian(in[0], o, n, which);
    return BatchStatus{};
  });
}

py::object euler_jacobian(py::handle angles, py::handle seq, py::handle passive_arg,
                          py::handle out) {
  const bool passive = flag_arg(passive_arg, "euler_jacobian", "passive");
  const eigrot::EulerAxes q = parse_axes("euler_jacobian", seq);
  Core core;
  const py::object a = short_angles("euler_jacobian", angles, q, seq, core);
  Batch<1> b("euler_jacobian", {{{a, "angles", core}}});
  return b.run(out, {3, 3, static_cast<py::ssize_t>(q.count)}, "", [q, passive](auto* o, const auto& in, const auto&,
                                                      index_t n) {
    kb::euler_jacobian(in[0], o, n, q, passive);
    return BatchStatus{};
  });
}

py::object opk_jacobian(py::handle opk, py::handle out) {
  Batch<1> b("opk_jacobian", {{{opk, "opk", {3}}}});
  return b.run(out, {3, 3, 3}, "", [](auto* o, const auto& in, const auto&, index_t n) {
    kb::opk_jacobian(in[0], o, n);
    return BatchStatus{};
  });
}

py::object euler_rate_matrix(py::handle angles, py::handle seq, bool space, py::handle out) {
  const EulerSequence q = parse_seq("euler_rate_matrix", seq);
  Batch<1> b("euler_rate_matrix", {{{angles, "angles", {3}}}});
  return b.run(out, {3, 3}, "", [q, space](auto* o, const auto& in, const auto&, index_t n) {
    kb::euler_rate_matrix(in[0], o, n, q, frame_of(space));
    return BatchStatus{};
  });
}

py::tuple euler_rates(py::handle angles, py::handle omega, py::handle seq, bool space,
                      double atol, py::handle out) {
  const EulerSequence q = parse_seq("euler_rates", seq);
  Batch<2> b("euler_rates", {{{angles, "angles", {3}}, {omega, "omega", {3}}}});
  BatchStatus g;
  py::object r = b.run(out, {3}, "",
                       [&g, q, space, atol](auto* o, const auto& in, const auto& st, index_t n) {
                         using T = scalar_of<decltype(in[0])>;
                         kb::euler_rates(in[0], st[0], in[1], st[1], o, n, q, frame_of(space),
                                         static_cast<T>(atol), g);
                         return BatchStatus{};
                       });
  return py::make_tuple(std::move(r), g.count,
                        g.count ? index_str(g.first, b.batch_shape()) : std::string());
}

py::object quat_to_matrix_jacobian(py::handle q, py::handle out) {
  Batch<1> b("quat_to_matrix_jacobian", {{{q, "q", {4}}}});
  return b.run(out, {3, 3, 4}, kZeroQ, [](auto* o, const auto& in, const auto&, index_t n) {
    return kb::quat_to_matrix_jacobian(in[0], o, n);
  });
}

py::tuple quat_rotate_jacobian(py::handle q, py::handle v) {
  Batch<2> b("quat_rotate_jacobian", {{{q, "q", {4}}, {v, "v", {3}}}});
  return b.run2({3, 4}, {3, 3}, kZeroQ,
                [](auto* o1, auto* o2, const auto& in, const auto& st, index_t n) {
                  return kb::quat_rotate_jacobian(in[0], st[0], in[1], st[1], o1, o2, n);
                });
}

py::tuple quat_multiply_jacobian(py::handle p, py::handle q) {
  Batch<2> b("quat_multiply_jacobian", {{{p, "p", {4}}, {q, "q", {4}}}});
  return b.run2({4, 4}, {4, 4}, "",
                [](auto* o1, auto* o2, const auto& in, const auto& st, index_t n) {
                  kb::quat_multiply_jacobian(in[0], st[0], in[1], st[1], o1, o2, n);
                  return BatchStatus{};
                });
}

py::object quat_rate(py::handle q, py::handle omega, bool space, py::handle out) {
  Batch<2> b("quat_rate", {{{q, "q", {4}}, {omega, "omega", {3}}}});
  return b.run(out, {4}, "", [space](auto* o, const auto& in, const auto& st, index_t n) {
    kb::quat_rate(in[0], st[0], in[1], st[1], o, n, frame_of(space));
    return BatchStatus{};
  });
}

py::object angular_velocity(py::handle q, py::handle q_dot, bool space, py::handle out) {
  Batch<2> b("angular_velocity", {{{q, "q", {4}}, {q_dot, "q_dot", {4}}}});
  return b.run(out, {3}, kZeroQ, [space](auto* o, const auto& in, const auto& st, index_t n) {
    return kb::angular_velocity(in[0], st[0], in[1], st[1], o, n, frame_of(space));
  });
}

py::object quat_integrate(py::handle q, py::handle omega, py::handle dt, bool space,
                          py::handle out) {
  Batch<3> b("quat_integrate", {{{q, "q", {4}}, {omega, "omega", {3}}, {dt, "dt", {}}}});
  return b.run(out, {4}, kZeroQ, [space](auto* o, const auto& in, const auto& st, index_t n) {
    return kb::quat_integrate(in[0], st[0], in[1], st[1], in[2], st[2], o, n, frame_of(space));
  });
}

}  // namespace

void bind_derivatives(py::module_& m) {
  using py::arg;
  const auto none = py::none();
  m.def("so3_hat", &so3_hat, arg("v"), arg("out") = none);
  m.def("so3_vee", &so3_vee, arg("S"), arg("out") = none);
  m.def(
      "so3_right_jacobian",
      [](py::handle r, py::handle out) {
        return so3_jacobian("so3_right_jacobian", So3Jacobian::right, r, out);
      },
      arg("r"), arg("out") = none);
  m.def(
      "so3_left_jacobian",
      [](py::handle r, py::handle out) {
        return so3_jacobian("so3_left_jacobian", So3Jacobian::left, r, out);
      },
      arg("r"), arg("out") = none);
  m.def(
      "so3_right_jacobian_inverse",
      [](py::handle r, py::handle out) {
        return so3_jacobian("so3_right_jacobian_inverse", So3Jacobian::right_inverse, r, out);
      },
      arg("r"), arg("out") = none);
  m.def(
      "so3_left_jacobian_inverse",
      [](py::handle r, py::handle out) {
        return so3_jacobian("so3_left_jacobian_inverse", So3Jacobian::left_inverse, r, out);
      },
      arg("r"), arg("out") = none);
  m.def("euler_jacobian", &euler_jacobian, arg("angles"), arg("seq"), arg("passive") = false,
        arg("out") = none);
  m.def("opk_jacobian", &opk_jacobian, arg("opk"), arg("out") = none);
  m.def("euler_rate_matrix", &euler_rate_matrix, arg("angles"), arg("seq"), arg("space") = false,
        arg("out") = none);
  m.def("euler_rates", &euler_rates, arg("angles"), arg("omega"), arg("seq"),
        arg("space") = false, arg("atol") = eigrot::gimbal_atol<double>, arg("out") = none);
  m.def("quat_to_matrix_jacobian", &quat_to_matrix_jacobian, arg("q"), arg("out") = none);
  m.def("quat_rotate_jacobian", &quat_rotate_jacobian, arg("q"), arg("v"));
  m.def("quat_multiply_jacobian", &quat_multiply_jacobian, arg("p"), arg("q"));
  m.def("quat_rate", &quat_rate, arg("q"), arg("omega"), arg("space") = false, arg("out") = none);
  m.def("angular_velocity", &angular_velocity, arg("q"), arg("q_dot"), arg("space") = false,
        arg("out") = none);
  m.def("quat_integrate", &quat_integrate, arg("q"), arg("omega"), arg("dt"),
        arg("space") = false, arg("out") = none);
}

}  // namespace eigrot_py
