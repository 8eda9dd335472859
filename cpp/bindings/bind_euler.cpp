// bind_euler.cpp - Euler angles (12 sequences) and omega-phi-kappa.
//
// Conversions to angles return (angles, n_gimbal, first_gimbal_index): the
// Python wrappers turn the count of rotations inside the gimbal-lock band into
// a warning, an error or nothing (gimbal="warn" / "raise" / "ignore").
#include <string>
#include <string_view>
#include <type_traits>

#include "angles.hpp"
#include "batching.hpp"
#include "eigrot/batch/euler.hpp"
#include "eigrot/euler.hpp"

namespace eigrot_py {

namespace {
constexpr const char* kValidAxes =
    "one to three letters from x, y, z with no two neighbours equal, all lower case "
    "(extrinsic: x y z xy yx ..., and the 3-axis xyz xzy yxz yzx zxy zyx xyx xzx yxy yzy "
    "zxz zyz) or all upper case (intrinsic: X XY ..., and XYZ XZY YXZ YZX ZXY ZYX XYX XZX "
    "YXY YZY ZXZ ZYZ)";
}  // namespace

// Sequences of 1 to 3 axes (scipy's from_euler "z", "XY"; eigrot::EulerAxes)
// for the functions from angles (euler_to_matrix, euler_to_quat,
// euler_jacobian); declared in angles.hpp.
eigrot::EulerAxes parse_axes(const char* fn, py::handle seq) {
  if (py::isinstance<py::str>(seq)) {
    Py_ssize_t len = 0;
    const char* u = PyUnicode_AsUTF8AndSize(seq.ptr(), &len);  // cached: no bytes object
    if (!u) throw py::error_already_set();
    if (const auto q = eigrot::parse_axes(std::string_view(u, static_cast<std::size_t>(len))))
      return *q;
    throw py::value_error(std::string(fn) + ": argument 'seq' must be " + kValidAxes + ", got " +
                          std::string(py::repr(seq)));
  }
  throw py::value_error(std::string(fn) + ": argument 'seq' must be a string of " + kValidAxes +
                        ", got " + std::string(py::repr(seq)));
}

/// The angles argument for a sequence of `axes.count` axes, as scipy reads it:
/// shape (..., count), and for one axis also a scalar (one rotation). Three
/// axes: the argument as it is (Batch checks it). Fewer: read as an array
/// here, so that the shape error can name the sequence.
py::object short_angles(const char* fn, py::handle angles, const eigrot::EulerAxes& axes,
                        py::handle seq, Core& core) {
  core = Core{static_cast<py::ssize_t>(axes.count)};
  if (axes.count == 3) return py::reinterpret_borrow<py::object>(angles);
  double v;
  if (axes.count == 1 && python_scalar(angles.ptr(), v)) {
    // one rotation about one axis, a Python number: Batch holds it as it is (core ())
    core = Core{};
    return py::reinterpret_borrow<py::object>(angles);
  }
  Precision p = Precision::f64;
  py::array a = to_array(angles, fn, "angles", p);
  const auto k = static_cast<py::ssize_t>(axes.count);
  if (a.ndim() == 0 && k == 1) return a.reshape({py::ssize_t(1)});
  if (a.ndim() == 0 || a.shape(a.ndim() - 1) != k) {
    const shape_t got(a.shape(), a.shape() + a.ndim());
    throw py::value_error(std::string(fn) + ": argument 'angles' must have shape (..., " +
                          std::to_string(k) + ") for the " + std::to_string(k) +
                          "-axis sequence " + std::string(py::repr(seq)) +
                          (k == 1 ? " (or be a scalar)" : "") + ", got shape " + shape_str(got));
  }
  return std::move(a);
}

namespace {
using eigrot::BatchStatus;
using eigrot::EulerSequence;
using eigrot::index_t;
namespace kb = eigrot::batch;

constexpr const char* kZeroQ = "zero-norm quaternion in argument 'q' (it is no rotation)";

/// kb::quat_to_euler as a named function object, shared by quat_to_euler and quat_to_opk
/// (kb::quat_to_opk is quat_to_euler of the opk sequence, passive): simd::call compiles
/// one flattened AVX2 copy of it per dtype, where a lambda per binding made one per
/// binding (~75 KB of code each). Its instructions per element are those of the copy per
/// binding (callgrind: quat_to_opk 207 -> 206). matrix_to_opk keeps a copy of its own:
/// there the opk sequence folded in as a constant saves 7 % (193 vs 207 per element).
struct QuatToEuler {
  EulerSequence seq;
  bool passive;
  double atol;
  BatchStatus* gimbal;
  template <class T, class In, class Step>
  BatchStatus operator()(T* o, const In& in, const Step&, index_t n) const {
    return kb::quat_to_euler(in[0], o, n, seq, passive, static_cast<T>(atol), *gimbal);
  }
};
py::object euler_to_matrix(py::handle angles, py::handle seq, py::handle passive_arg,
                           py::handle out) {
  const bool passive = flag_arg(passive_arg, "euler_to_matrix", "passive");
  const eigrot::EulerAxes q = parse_axes("euler_to_matrix", seq);
  Core core;
  const py::object a = short_angles("euler_to_matrix", angles, q, seq, core);
  Batch<1> b("euler_to_matrix", {{{a, "angles", core}}});
  return b.run(out, {3, 3}, "", [q, passive](auto* o, const auto& in, const auto&, index_t n) {
    kb::euler_to_matrix(in[0], o, n, q, passive);
    return BatchStatus{};
  });
}

py::object euler_to_quat(py::handle angles, py::handle seq, py::handle passive_arg,
                         py::handle out) {
  const bool passive = flag_arg(passive_arg, "euler_to_quat", "passive");
  const eigrot::EulerAxes q = parse_axes("euler_to_quat", seq);
  Core core;
  const py::object a = short_angles("euler_to_quat", angles, q, seq, core);
  Batch<1> b("euler_to_quat", {{{a, "angles", core}}});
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
  py::object r = b.run(out, {3}, kZeroQ, QuatToEuler{q, passive, atol, &g});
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
  // kb::quat_to_opk, through quat_to_euler's copy
  py::object r = b.run(out, {3}, kZeroQ, QuatToEuler{eigrot::opk_sequence, true, atol, &g});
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
