// bind_davenport.cpp - Davenport angles and unwrap_euler.
//
// Conversions to angles return (angles, n_gimbal, first_gimbal_index) like
// bind_euler.cpp; the Python wrappers turn the count into a warning, an error
// or nothing (gimbal="warn" / "raise" / "ignore").
#include <string>
#include <string_view>

#include "batching.hpp"
#include "eigrot/batch/davenport.hpp"
#include "eigrot/batch/euler_series.hpp"
#include "eigrot/euler.hpp"

namespace eigrot_py {

namespace {
using eigrot::BatchStatus;
using eigrot::index_t;
namespace kb = eigrot::batch;

template <class T>
using scalar_t = std::remove_const_t<std::remove_pointer_t<std::decay_t<T>>>;

constexpr const char* kBadAxes =
    "argument 'axes' must hold three non-zero axes (rows) with the second perpendicular to the "
    "first and to the third (|n1 . n2| and |n2 . n3| of the unit axes at most 1e-7)";

bool parse_order(const char* fn, py::handle order) {
  if (py::isinstance<py::str>(order)) {
    Py_ssize_t len = 0;
    const char* u = PyUnicode_AsUTF8AndSize(order.ptr(), &len);  // cached: no bytes object
    if (!u) throw py::error_already_set();
    const std::string_view s(u, static_cast<std::size_t>(len));
    if (s == "e" || s == "extrinsic") return false;
    if (s == "i" || s == "intrinsic") return true;
  }
  throw py::value_error(std::string(fn) +
                        ": argument 'order' must be 'e' / 'extrinsic' or 'i' / 'intrinsic', got " +
                        std::string(py::repr(order)));
}

/// Raise ValueError unless every set of axes is valid (checked on its own,
/// in the axes' own precision, before the conversion). Straight over the
/// prepared axes: no bool array and no second kernel call (at N = 1 those
/// had cost more than the conversion).
template <class T>
bool one_set_valid(const py::array& a) {
  const T* p = static_cast<const T*>(a.data());
  bool ok = false;
  auto check = [p, &ok] { ok = eigrot::davenport_axes_valid(eigrot::load_mat(p)); };
  simd::call(check);
  return ok;
}

void require_axes(const char* fn, py::handle axes) {
  if (py::isinstance<py::array>(axes)) {
    // One valid set of axes, kernel-ready (the N = 1 call): checked in place,
    // in its own precision as below. Anything else, and a failure, go on
    // below (which raises).
    const auto a = py::reinterpret_borrow<py::array>(axes);
    if (a.ndim() == 2 && a.shape(0) == 3 && a.shape(1) == 3) {
      if (kernel_ready(a, npy_type_num<double>()) && one_set_valid<double>(a)) return;
      if (kernel_ready(a, npy_type_num<float>()) && one_set_valid<float>(a)) return;
    }
  }
  Batch<1> ba(fn, {{{axes, "axes", {3, 3}}}});
  BatchStatus st;
  auto check = [&ba, &st](auto tag) {
    using T = decltype(tag);
    ba.template prepare<T>();
    const T* p = ba.template ptr<T>(0);
    const index_t step = ba.step(0), n = static_cast<index_t>(ba.size());
    auto loop = [p, step, n, &st]() {
      for (index_t i = 0; i < n; ++i)
        if (!eigrot::davenport_axes_valid(eigrot::load_mat(p + i * step))) st.flag(i);
    };
    if (n >= kGilReleaseMin) {
      py::gil_scoped_release nogil;
      simd::call(loop);
    } else {
      simd::call(loop);
    }
  };
  if (ba.is_f32())
    check(float{});
  else
    check(double{});
  if (st) ba.fail(st, kBadAxes);
}

py::object davenport_to_matrix(py::handle axes, py::handle angles, py::handle order,
                               py::handle out) {
  const char* fn = "davenport_to_matrix";
  const bool intrinsic = parse_order(fn, order);
  Batch<2> b(fn, {{{axes, "axes", {3, 3}}, {angles, "angles", {3}}}});
  require_axes(fn, axes);
  return b.run(out, {3, 3}, "", [intrinsic](auto* o, const auto& in, const auto& st, index_t n) {
    kb::davenport_to_matrix(in[0], st[0], in[1], st[1], o, n, intrinsic);
    return BatchStatus{};
  });
}

py::object davenport_to_quat(py::handle axes, py::handle angles, py::handle order,
                             py::handle out) {
  const char* fn = "davenport_to_quat";
  const bool intrinsic = parse_order(fn, order);
  Batch<2> b(fn, {{{axes, "axes", {3, 3}}, {angles, "angles", {3}}}});
  require_axes(fn, axes);
  return b.run(out, {4}, "", [intrinsic](auto* o, const auto& in, const auto& st, index_t n) {
    kb::davenport_to_quat(in[0], st[0], in[1], st[1], o, n, intrinsic);
    return BatchStatus{};
  });
}

/// The angles alone when no rotation is near gimbal lock (the common case:
/// no tuple to build and unpack at N = 1), else (angles, n_gimbal,
/// first_gimbal_index) for the Python wrapper's gimbal policy.
py::object with_gimbal(const shape_t& batch, py::object angles, const BatchStatus& g) {
  if (!g.count) return angles;
  return py::make_tuple(std::move(angles), g.count, index_str(g.first, batch));
}

py::object matrix_to_davenport(py::handle M, py::handle axes, py::handle order,
                               py::handle check_arg, py::handle out, double atol) {
  const char* fn = "matrix_to_davenport";
  const bool intrinsic = parse_order(fn, order);
  const bool check = flag_arg(check_arg, fn, "check");
  Batch<2> b(fn, {{{M, "M", {3, 3}}, {axes, "axes", {3, 3}}}});
  require_axes(fn, axes);
  BatchStatus g;
  py::object r = b.run(out, {3}, kNotRotation,
                       [&g, intrinsic, check, atol](auto* o, const auto& in, const auto& st,
                                                    index_t n) {
                         using T = scalar_t<decltype(in[0])>;
                         return kb::matrix_to_davenport(in[0], st[0], in[1], st[1], o, n,
                                                        intrinsic, check, static_cast<T>(atol),
                                                        g);
                       });
  return with_gimbal(b.batch_shape(), std::move(r), g);
}

py::object quat_to_davenport(py::handle q, py::handle axes, py::handle order, py::handle out,
                             double atol) {
  const char* fn = "quat_to_davenport";
  const bool intrinsic = parse_order(fn, order);
  Batch<2> b(fn, {{{q, "q", {4}}, {axes, "axes", {3, 3}}}});
  require_axes(fn, axes);
  BatchStatus g;
  py::object r = b.run(out, {3}, "zero-norm quaternion in argument 'q' (it is no rotation)",
                       [&g, intrinsic, atol](auto* o, const auto& in, const auto& st,
                                             index_t n) {
                         using T = scalar_t<decltype(in[0])>;
                         return kb::quat_to_davenport(in[0], st[0], in[1], st[1], o, n, intrinsic,
                                                      static_cast<T>(atol), g);
                       });
  return with_gimbal(b.batch_shape(), std::move(r), g);
}

/// unwrap_euler over the second-to-last axis of `angles` (the Python side
/// moves the time axis there): shape (..., m, 3).
py::object unwrap_euler(py::handle angles, py::handle seq) {
  const char* fn = "unwrap_euler";
  bool proper = false;
  if (py::isinstance<py::str>(seq)) {
    Py_ssize_t len = 0;
    const char* u = PyUnicode_AsUTF8AndSize(seq.ptr(), &len);  // cached: no bytes object
    if (!u) throw py::error_already_set();
    const auto s = eigrot::parse_sequence(std::string_view(u, static_cast<std::size_t>(len)));
    if (!s)
      throw py::value_error(std::string(fn) + ": argument 'seq' must be an Euler sequence of "
                            "three letters from x, y, z with no two neighbours equal, all lower "
                            "or all upper case, got " + std::string(py::repr(seq)));
    proper = s->proper();
  } else {
    throw py::value_error(std::string(fn) + ": argument 'seq' must be a string (an Euler "
                          "sequence such as 'xyz' or 'ZYX'), got " + std::string(py::repr(seq)));
  }
  Precision p;
  const py::array a = to_array(angles, fn, "angles", p);
  if (a.ndim() < 2 || a.shape(a.ndim() - 1) != 3)
    throw py::value_error(std::string(fn) + ": argument 'angles' must have shape (..., m, 3), "
                          "got shape " + shape_str(shape_t(a.shape(), a.shape() + a.ndim())));
  const py::ssize_t m = a.shape(a.ndim() - 2);
  Batch<1> b(fn, {{{a, "angles", {m, 3}}}});
  return b.run(py::none(), {m, 3}, "",
               [m, proper](auto* o, const auto& in, const auto& st, index_t n) {
                 kb::unwrap_euler(in[0], st[0], o, n, index_t(m), proper);
                 return BatchStatus{};
               });
}

}  // namespace

void bind_davenport(py::module_& m) {
  using py::arg;
  const auto none = py::none();
  m.def("davenport_to_matrix", &davenport_to_matrix, arg("axes"), arg("angles"),
        arg("order") = "e", arg("out") = none);
  m.def("davenport_to_quat", &davenport_to_quat, arg("axes"), arg("angles"), arg("order") = "e",
        arg("out") = none);
  // atol last, after out: the Python wrappers pass it only to change it
  m.def("matrix_to_davenport", &matrix_to_davenport, arg("M"), arg("axes"), arg("order") = "e",
        arg("check") = true, arg("out") = none, arg("atol") = eigrot::gimbal_atol<double>);
  m.def("quat_to_davenport", &quat_to_davenport, arg("q"), arg("axes"), arg("order") = "e",
        arg("out") = none, arg("atol") = eigrot::gimbal_atol<double>);
  m.def("_unwrap_euler", &unwrap_euler, arg("angles"), arg("seq"));
}

}  // namespace eigrot_py
