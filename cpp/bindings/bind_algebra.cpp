// bind_algebra.cpp - exp / log / power, slerp, angles between rotations,
// quat_between, quat_canonical, quat_continuous (eigrot/algebra.hpp).
#include <string>

#include "batching.hpp"
#include "eigrot/batch/algebra.hpp"

namespace eigrot_py {

namespace {
using eigrot::BatchStatus;
using eigrot::index_t;
namespace kb = eigrot::batch;

constexpr const char* kZeroQ = "zero-norm quaternion in argument 'q' (it is no rotation)";

/// Run a two-argument kernel whose status says which argument failed first,
/// and raise the ValueError naming that argument (msgs[0] or msgs[1]).
template <class B, class F>
py::object run_two(B& b, py::handle out, const Core& core, const char* const (&msgs)[2],
                   F&& kernel) {
  BatchStatus st;
  int which = 0;
  py::object r = b.run(out, core, "", [&](auto* o, const auto& in, const auto& s, index_t n) {
    st = kernel(o, in, s, n, &which);
    return BatchStatus{};
  });
  if (st) b.fail(st, msgs[which]);
  return r;
}

py::object quat_exp(py::handle q, py::handle out) {
  Batch<1> b("quat_exp", {{{q, "q", {4}}}});
  return b.run(out, {4}, "", [](auto* o, const auto& in, const auto&, index_t n) {
    kb::quat_exp(in[0], o, n);
    return BatchStatus{};
  });
}

py::object quat_log(py::handle q, py::handle out) {
  Batch<1> b("quat_log", {{{q, "q", {4}}}});
  return b.run(out, {4}, "zero-norm quaternion in argument 'q' (it has no logarithm)",
               [](auto* o, const auto& in, const auto&, index_t n) {
                 return kb::quat_log(in[0], o, n);
               });
}

py::object quat_power(py::handle q, py::handle t, py::handle out) {
  Batch<2> b("quat_power", {{{q, "q", {4}}, {t, "t", {}}}});
  return b.run(out, {4}, "zero-norm quaternion in argument 'q' (it has no power)",
               [](auto* o, const auto& in, const auto& s, index_t n) {
                 return kb::quat_power(in[0], s[0], in[1], s[1], o, n);
               });
}

py::object quat_slerp(py::handle p, py::handle q, py::handle t, py::handle out) {
  Batch<3> b("quat_slerp", {{{p, "p", {4}}, {q, "q", {4}}, {t, "t", {}}}});
  static const char* const msgs[2] = {
      "zero-norm quaternion in argument 'p' (it is no rotation)", kZeroQ};
  return run_two(b, out, {4}, msgs, [](auto* o, const auto& in, const auto& s, index_t n, int* w) {
    return kb::quat_slerp(in[0], s[0], in[1], s[1], in[2], s[2], o, n, w);
  });
}

py::object quat_angle(py::handle p, py::handle q, py::handle out) {
  Batch<2> b("quat_angle", {{{p, "p", {4}}, {q, "q", {4}}}});
  static const char* const msgs[2] = {
      "zero-norm quaternion in argument 'p' (it is no rotation)", kZeroQ};
  return run_two(b, out, {}, msgs, [](auto* o, const auto& in, const auto& s, index_t n, int* w) {
    return kb::quat_angle(in[0], s[0], in[1], s[1], o, n, w);
  });
}

py::object matrix_angle(py::handle A, py::handle B, py::handle check_arg, py::handle out) {
  const bool check = flag_arg(check_arg, "matrix_angle", "check");
  Batch<2> b("matrix_angle", {{{A, "A", {3, 3}}, {B, "B", {3, 3}}}});
  static const char* const msgs[2] = {
      "argument 'A' is not a rotation matrix (A A^T - I or cof(A) - A exceeds 1e-4, e.g. a "
      "reflection, a scaled matrix or garbage; pass check=False to use it anyway)",
      "argument 'B' is not a rotation matrix (B B^T - I or cof(B) - B exceeds 1e-4, e.g. a "
      "reflection, a scaled matrix or garbage; pass check=False to use it anyway)"};
  return run_two(b, out, {}, msgs,
                 [check](auto* o, const auto& in, const auto& s, index_t n, int* w) {
                   return kb::matrix_angle(in[0], s[0], in[1], s[1], o, n, check, w);
                 });
}

py::object quat_between(py::handle u, py::handle v, py::handle out) {
  Batch<2> b("quat_between", {{{u, "u", {3}}, {v, "v", {3}}}});
  static const char* const msgs[2] = {"zero vector in argument 'u' (it has no direction)",
                                      "zero vector in argument 'v' (it has no direction)"};
  return run_two(b, out, {4}, msgs, [](auto* o, const auto& in, const auto& s, index_t n, int* w) {
    return kb::quat_between(in[0], s[0], in[1], s[1], o, n, w);
  });
}

py::object quat_canonical(py::handle q, py::handle out) {
  Batch<1> b("quat_canonical", {{{q, "q", {4}}}});
  return b.run(out, {4}, "", [](auto* o, const auto& in, const auto&, index_t n) {
    kb::quat_canonical(in[0], o, n);
    return BatchStatus{};
  });
}

/// quat_continuous(q, axis, out): the series run along batch axis `axis`.
/// The axis is moved next to the core (a view; Batch copies it contiguous),
/// the kernel runs over (..., L, 4) elements, and the result is moved back.
py::object quat_continuous(py::handle q, py::handle axis_arg, py::handle out) {
  const char* fn = "quat_continuous";
  Precision prec = Precision::f64;
  py::array a = to_array(q, fn, "q", prec);
  const py::ssize_t nd = a.ndim();
  if (nd < 1 || a.shape(nd - 1) != 4) fail_core_shape(fn, "q", {4}, a);
  PyObject* idx = PyNumber_Index(axis_arg.ptr());
  if (!idx) {
    PyErr_Clear();
    throw py::type_error(std::string(fn) + ": argument 'axis' must be an integer, got " +
                         std::string(py::repr(axis_arg)));
  }
  const long long ax_in = PyLong_AsLongLong(idx);
  Py_DECREF(idx);
  if (PyErr_Occurred()) PyErr_Clear();
  const py::ssize_t nb = nd - 1;  // batch dimensions
  if (nb == 0) {
    // one quaternion: a series of one, returned unchanged (axis 0 or -1 only)
    if (ax_in != 0 && ax_in != -1)
      throw py::value_error(std::string(fn) + ": axis " + std::to_string(ax_in) +
                            " is out of bounds for a single quaternion");
    Batch<1> b(fn, {{{a, "q", {4}}}});
    return b.run(out, {4}, "", [](auto* o, const auto& in, const auto&, index_t n) {
      for (index_t i = 0; i < 4 * n; ++i) o[i] = in[0][i];
      return BatchStatus{};
    });
  }
  if (ax_in < -nb || ax_in >= nb)
    throw py::value_error(std::string(fn) + ": axis " + std::to_string(ax_in) +
                          " is out of bounds for the batch shape " +
                          shape_str(shape_t(a.shape(), a.shape() + nb)) + " of argument 'q'");
  const py::ssize_t ax = ax_in < 0 ? ax_in + nb : ax_in;
  auto np = py::module_::import("numpy");
  const bool moved = ax != nb - 1;
  py::array src = moved ? py::array(np.attr("moveaxis")(a, ax, nb - 1)) : a;
  const py::ssize_t L = src.shape(nb - 1);
  Batch<1> b(fn, {{{src, "q", {L, 4}}}});
  auto kernel = [L](auto* o, const auto& in, const auto&, index_t n) {
    kb::quat_continuous(in[0], o, n, static_cast<index_t>(L));
    return BatchStatus{};
  };
  if (!moved) return b.run(out, {L, 4}, "", kernel);
  if (!out.is_none()) {  // validate first, as every out= (exact shape and dtype)
    if (!py::isinstance<py::array>(out))
      throw py::value_error(std::string(fn) + ": out= must be a numpy.ndarray, got " +
                            std::string(py::str(py::type::handle_of(out).attr("__name__"))));
    check_out(fn, py::reinterpret_borrow<py::array>(out), shape_t(a.shape(), a.shape() + nd),
              b.is_f32() ? py::dtype::of<float>() : py::dtype::of<double>());
  }
  py::object r = b.run(py::none(), {L, 4}, "", kernel);
  py::object back = np.attr("moveaxis")(r, nb - 1, ax);
  if (out.is_none()) return np.attr("ascontiguousarray")(back);
  np.attr("copyto")(out, back);
  return py::reinterpret_borrow<py::object>(out);
}

}  // namespace

void bind_algebra(py::module_& m) {
  using py::arg;
  const auto none = py::none();
  m.def("quat_exp", &quat_exp, arg("q"), arg("out") = none);
  m.def("quat_log", &quat_log, arg("q"), arg("out") = none);
  m.def("quat_power", &quat_power, arg("q"), arg("t"), arg("out") = none);
  m.def("quat_slerp", &quat_slerp, arg("p"), arg("q"), arg("t"), arg("out") = none);
  m.def("quat_angle", &quat_angle, arg("p"), arg("q"), arg("out") = none);
  m.def("matrix_angle", &matrix_angle, arg("A"), arg("B"), arg("check") = true,
        arg("out") = none);
  m.def("quat_between", &quat_between, arg("u"), arg("v"), arg("out") = none);
  m.def("quat_canonical", &quat_canonical, arg("q"), arg("out") = none);
  m.def("quat_continuous", &quat_continuous, arg("q"), arg("axis") = 0, arg("out") = none);
}

}  // namespace eigrot_py
