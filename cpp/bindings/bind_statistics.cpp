// bind_statistics.cpp - quaternion mean, align_vectors, random quaternions.
//
// The reductions are exposed as their two steps (private functions of
// eigrot._core, used by python/eigrot/_statistics.py): `*_sums` reduces the
// second-to-last axis of its inputs (the Python side moves the reduced axes
// there) to packed additive sums, `*_finish` turns sums into results. The
// group axis is part of each argument's core shape, (m, 4) or (m, 3) with m
// taken from the first argument, so Batch<K> does the dtype, layout and
// broadcasting work over the remaining batch axes as everywhere else.
// Reductions release the GIL by the amount of work (elements), not by the
// number of groups, so they use run_outputs below instead of Batch::run.
#include <cstdint>
#include <string>

#include "batching.hpp"
#include "eigrot/batch/statistics.hpp"

namespace eigrot_py {

namespace {
using eigrot::BatchStatus;
using eigrot::index_t;
namespace kb = eigrot::batch;

/// A null pointer of the type of p (for kernels called without weights).
template <class P>
P null_like(const P&) noexcept {
  return nullptr;
}

/// Run `kernel(outs, in, step)` with NO fresh outputs of the batch shape of
/// `b` and the given core shapes (outs[0] may be the user's out=), releasing
/// the GIL when `work` (elements to touch) is large. Returns the outputs;
/// 0-d results of a single call come back as numpy scalars.
template <std::size_t NO, std::size_t K, class F>
std::array<py::object, NO> run_outputs(Batch<K>& b, const std::array<Core, NO>& cores,
                                       py::handle out, py::ssize_t work, const char* what,
                                       F&& kernel) {
  auto go = [&](auto tag) {
    using T = decltype(tag);
    b.template prepare<T>();
    std::array<py::array, NO> o = null_arrays<NO>();
    std::array<T*, NO> op{};
    for (std::size_t k = 0; k < NO; ++k) {
      Shape s(b.batch_shape());
      for (auto d : cores[k]) s.push_back(d);
      if (k == 0 && !out.is_none()) {
        if (!py::isinstance<py::array>(out))
          throw py::value_error(std::string(b.fn()) + ": out= must be a numpy.ndarray, got " +
                                std::string(py::str(py::type::handle_of(out).attr("__name__"))));
        o[k] = py::reinterpret_borrow<py::array>(out);
        check_out(b.fn(), o[k], s, npy_type_num<T>());
      } else {
        o[k] = new_array(npy_type_num<T>(), s);
      }
      op[k] = static_cast<T*>(o[k].mutable_data());
    }
    std::array<const T*, K> in{};
    std::array<index_t, K> step{};
    for (std::size_t i = 0; i < K; ++i) in[i] = b.template ptr<T>(i), step[i] = b.step(i);
    BatchStatus st;
    if (b.size() > 0) {
      if (work >= kGilReleaseMin) {
        py::gil_scoped_release nogil;
        st = simd::call(kernel, op, in, step);
      } else {
        st = simd::call(kernel, op, in, step);
      }
    }
    if (st) b.fail(st, what);
    std::array<py::object, NO> r;
    for (std::size_t k = 0; k < NO; ++k) {
      const bool scalar = b.batch_shape().empty() && cores[k].empty() && (k > 0 || out.is_none());
      r[k] = scalar ? py::object(o[k][py::tuple()]) : py::object(o[k]);
    }
    return r;
  };
  if (b.is_f32()) return go(float{});
  return go(double{});
}

/// Length m of the reduced (second-to-last) axis of `obj`, whose last axis
/// must be `last` (the Python wrappers check the shapes with clear messages
/// first; this is the safety net of the private functions).
py::ssize_t group_len(const char* fn, const char* name, py::handle obj, py::ssize_t last) {
  Precision p;
  const py::array a = to_array(obj, fn, name, p);
  if (a.ndim() < 2 || a.shape(a.ndim() - 1) != last)
    throw py::value_error(std::string(fn) + ": argument '" + name + "' must have shape (..., m, " +
                          std::to_string(last) + "), got shape " +
                          shape_str(shape_t(a.shape(), a.shape() + a.ndim())));
  return a.shape(a.ndim() - 2);
}

constexpr const char* kZeroQ = "zero-norm quaternion in argument 'q' (it is no rotation)";

py::object quat_mean_sums(py::handle q, py::handle w) {
  const char* fn = "quat_mean";
  const py::ssize_t m = group_len(fn, "q", q, 4);
  if (w.is_none()) {
    Batch<1> b(fn, {{{q, "q", {m, 4}}}});
    const py::ssize_t work = b.size() * m;
    return run_outputs<1>(b, {Core{eigrot::kQuatMeanSums}}, py::none(), work, kZeroQ,
                          [m, n = b.size()](auto& o, const auto& in, const auto& st) {
                            return kb::quat_mean_sums(in[0], st[0], null_like(in[0]), 0,
                                                      index_t(n), index_t(m), o[0]);
                          })[0];
  }
  Batch<2> b(fn, {{{q, "q", {m, 4}}, {w, "weights", {m}}}});
  const py::ssize_t work = b.size() * m;
  return run_outputs<1>(b, {Core{eigrot::kQuatMeanSums}}, py::none(), work, kZeroQ,
                        [m, n = b.size()](auto& o, const auto& in, const auto& st) {
                          return kb::quat_mean_sums(in[0], st[0], in[1], st[1], index_t(n),
                                                    index_t(m), o[0]);
                        })[0];
}

py::object quat_mean_finish(py::handle sums, py::handle out) {
  Batch<1> b("quat_mean", {{{sums, "sums", {eigrot::kQuatMeanSums}}}});
  return run_outputs<1>(b, {Core{4}}, out, b.size() * 64, "",
                        [n = b.size()](auto& o, const auto& in, const auto&) {
                          kb::quat_mean_finish(in[0], o[0], index_t(n));
                          return BatchStatus{};
                        })[0];
}

py::object align_vectors_sums(py::handle a, py::handle bv, py::handle w) {
  const char* fn = "align_vectors";
  const py::ssize_t m = group_len(fn, "a", a, 3);
  if (w.is_none()) {
    Batch<2> b(fn, {{{a, "a", {m, 3}}, {bv, "b", {m, 3}}}});
    return run_outputs<1>(b, {Core{eigrot::kAlignSums}}, py::none(), b.size() * m, "",
                          [m, n = b.size()](auto& o, const auto& in, const auto& st) {
                            kb::align_vectors_sums(in[0], st[0], in[1], st[1],
                                                   null_like(in[0]), 0, index_t(n),
                                                   index_t(m), o[0]);
                            return BatchStatus{};
                          })[0];
  }
  Batch<3> b(fn, {{{a, "a", {m, 3}}, {bv, "b", {m, 3}}, {w, "weights", {m}}}});
  return run_outputs<1>(b, {Core{eigrot::kAlignSums}}, py::none(), b.size() * m, "",
                        [m, n = b.size()](auto& o, const auto& in, const auto& st) {
                          kb::align_vectors_sums(in[0], st[0], in[1], st[1], in[2], st[2],
                                                 index_t(n), index_t(m), o[0]);
                          return BatchStatus{};
                        })[0];
}

py::tuple align_vectors_finish(py::handle sums, py::handle sens_arg) {
  const bool sens = flag_arg(sens_arg, "align_vectors", "return_sensitivity");
  Batch<1> b("align_vectors", {{{sums, "sums", {eigrot::kAlignSums}}}});
  if (!sens) {
    auto r = run_outputs<2>(b, {Core{4}, Core{}}, py::none(), b.size() * 64, "",
                            [n = b.size()](auto& o, const auto& in, const auto&) {
                              kb::align_vectors_finish(in[0], o[0], o[1],
                                                       null_like(o[0]), index_t(n));
                              return BatchStatus{};
                            });
    return py::make_tuple(r[0], r[1]);
  }
  auto r = run_outputs<3>(b, {Core{4}, Core{}, Core{3, 3}}, py::none(), b.size() * 64, "",
                          [n = b.size()](auto& o, const auto& in, const auto&) {
                            kb::align_vectors_finish(in[0], o[0], o[1], o[2], index_t(n));
                            return BatchStatus{};
                          });
  return py::make_tuple(r[0], r[1], r[2]);
}

py::object align_vectors_rssd(py::handle a, py::handle bv, py::handle w, py::handle q) {
  const char* fn = "align_vectors";
  const py::ssize_t m = group_len(fn, "a", a, 3);
  if (w.is_none()) {
    Batch<3> b(fn, {{{a, "a", {m, 3}}, {bv, "b", {m, 3}}, {q, "q", {4}}}});
    return run_outputs<1>(b, {Core{}}, py::none(), b.size() * m, "",
                          [m, n = b.size()](auto& o, const auto& in, const auto& st) {
                            kb::align_vectors_rssd(in[0], st[0], in[1], st[1],
                                                   null_like(in[0]), 0, in[2], st[2],
                                                   index_t(n), index_t(m), o[0]);
                            return BatchStatus{};
                          })[0];
  }
  Batch<4> b(fn, {{{a, "a", {m, 3}}, {bv, "b", {m, 3}}, {w, "weights", {m}}, {q, "q", {4}}}});
  return run_outputs<1>(b, {Core{}}, py::none(), b.size() * m, "",
                        [m, n = b.size()](auto& o, const auto& in, const auto& st) {
                          kb::align_vectors_rssd(in[0], st[0], in[1], st[1], in[2], st[2], in[3],
                                                 st[3], index_t(n), index_t(m), o[0]);
                          return BatchStatus{};
                        })[0];
}

/// The float type both arrays hold, kernel-ready as they are (exact ndarrays,
/// C-contiguous, aligned, native float64 or float32), else 0: the single-set
/// entry points below take only such input and leave the rest to the general path.
int ready_type(py::handle x, py::handle y = py::handle()) {
  if (!py::isinstance<py::array>(x)) return 0;
  const auto a = py::reinterpret_borrow<py::array>(x);
  int t = 0;
  if (kernel_ready(a, npy_type_num<double>())) t = npy_type_num<double>();
  else if (kernel_ready(a, npy_type_num<float>())) t = npy_type_num<float>();
  if (!t || !y) return t;
  if (!py::isinstance<py::array>(y) || !kernel_ready(py::reinterpret_borrow<py::array>(y), t))
    return 0;
  return t;
}

/// quat_mean(q) of every quaternion of a kernel-ready q of shape (..., 4),
/// no weights, axis=None, no out=: the sums and the finish of the general
/// path (the same kernels, the sums rounded to q's dtype in between as
/// there) in one call. None when the general path must run instead (other
/// input, an empty q, a zero quaternion: it raises the errors).
py::object quat_mean_one(py::handle q) {
  const int tn = ready_type(q);
  if (!tn) return py::none();
  const auto a = py::reinterpret_borrow<py::array>(q);
  const py::ssize_t nd = a.ndim();
  if (nd < 1 || a.shape(nd - 1) != 4 || a.size() == 0) return py::none();
  const index_t m = static_cast<index_t>(a.size() / 4);
  auto go = [&](auto tag) -> py::object {
    using T = decltype(tag);
    const T* qp = static_cast<const T*>(a.data());
    T sums[eigrot::kQuatMeanSums];
    BatchStatus st;
    auto run_sums = [&] { return kb::quat_mean_sums(qp, 0, null_like(qp), 0, 1, m, sums); };
    if (m >= kGilReleaseMin) {
      py::gil_scoped_release nogil;
      st = simd::call(run_sums);
    } else {
      st = simd::call(run_sums);
    }
    if (st) return py::none();
    double sd[eigrot::kQuatMeanSums];
    for (int k = 0; k < eigrot::kQuatMeanSums; ++k) sd[k] = double(sums[k]);
    if (!eigrot::quat_mean_sums_ok(sd)) return py::none();
    py::array o = new_array(npy_type_num<T>(), Shape{4});
    T* op = static_cast<T*>(o.mutable_data());
    auto finish = [&] { kb::quat_mean_finish(sums, op, 1); };
    simd::call(finish);
    return std::move(o);
  };
  if (tn == npy_type_num<float>()) return go(float{});
  return go(double{});
}

/// Whether one set's packed align_vectors sums pass every test of
/// align_vectors (eigrot::align_sums_status, and no sensitivity matrix where
/// the primary pair decides the rotation: an infinite weight or N = 1).
bool align_sums_ok(const double* p, bool sens) {
  if (eigrot::align_sums_status(p) != eigrot::AlignStatus::ok) return false;
  return !(sens && (p[12] == 1.0 || p[11] == 1.0));
}

/// The packed sums of one set (kernel-ready as ready_type says, 1-D, `k`
/// entries) as doubles in `d`; false for anything else (the caller's general path).
bool one_set_sums(py::handle sums, int k, double* d) {
  const int tn = ready_type(sums);
  if (!tn) return false;
  const auto a = py::reinterpret_borrow<py::array>(sums);
  if (a.ndim() != 1 || a.shape(0) != k) return false;
  auto copy = [&](auto tag) {
    const auto* p = static_cast<const decltype(tag)*>(a.data());
    for (int i = 0; i < k; ++i) d[i] = double(p[i]);
  };
  if (tn == npy_type_num<float>()) copy(float{});
  else copy(double{});
  return true;
}

/// _statistics.py's test of one set's sums before the finish (the errors
/// come from its general checks when this is False).
bool align_sums_ok_py(py::handle sums, bool sens) {
  double d[eigrot::kAlignSums];
  return one_set_sums(sums, eigrot::kAlignSums, d) && align_sums_ok(d, sens);
}

bool quat_mean_sums_ok_py(py::handle sums) {
  double d[eigrot::kQuatMeanSums];
  return one_set_sums(sums, eigrot::kQuatMeanSums, d) && eigrot::quat_mean_sums_ok(d);
}

/// align_vectors(a, b) of one set, kernel-ready a and b of the same dtype and
/// shape (3,) or (N, 3), no weights: the sums, their checks, the finish and
/// the rssd of the general path in one call. None when the general path must
/// run instead (other input, or sums that fail a check: it raises the errors).
py::object align_vectors_one(py::handle a_obj, py::handle b_obj, py::handle sens_arg) {
  const bool sens = flag_arg(sens_arg, "align_vectors", "return_sensitivity");
  const int tn = ready_type(a_obj, b_obj);
  if (!tn) return py::none();
  const auto a = py::reinterpret_borrow<py::array>(a_obj);
  const auto b = py::reinterpret_borrow<py::array>(b_obj);
  if (a.ndim() != b.ndim() || a.ndim() < 1 || a.ndim() > 2 || a.shape(a.ndim() - 1) != 3 ||
      b.shape(b.ndim() - 1) != 3 || a.size() != b.size() || a.size() == 0)
    return py::none();
  const index_t m = static_cast<index_t>(a.size() / 3);
  auto go = [&](auto tag) -> py::object {
    using T = decltype(tag);
    const T* ap = static_cast<const T*>(a.data());
    const T* bp = static_cast<const T*>(b.data());
    T s[eigrot::kAlignSums];
    auto sums = [&] { kb::align_vectors_sums(ap, 0, bp, 0, null_like(ap), 0, 1, m, s); };
    if (m >= kGilReleaseMin) {
      py::gil_scoped_release nogil;
      simd::call(sums);
    } else {
      simd::call(sums);
    }
    // the general path's test, on the same (dtype-rounded) sums
    double sd[eigrot::kAlignSums];
    for (int k = 0; k < eigrot::kAlignSums; ++k) sd[k] = double(s[k]);
    if (!align_sums_ok(sd, sens)) return py::none();
    py::array q = new_array(npy_type_num<T>(), Shape{4});
    py::array sm = sens ? new_array(npy_type_num<T>(), Shape{3, 3}) : null_array();
    T* qp = static_cast<T*>(q.mutable_data());
    T* smp = sens ? static_cast<T*>(sm.mutable_data()) : nullptr;
    T rssd_sums = 0, rssd = 0;
    auto finish = [&] {
      kb::align_vectors_finish(s, qp, &rssd_sums, smp, 1);
      kb::align_vectors_rssd(ap, 0, bp, 0, null_like(ap), 0, qp, 0, 1, m, &rssd);
    };
    if (m >= kGilReleaseMin) {
      py::gil_scoped_release nogil;
      simd::call(finish);
    } else {
      simd::call(finish);
    }
    py::object r = numpy_scalar<T>(&rssd);
    if (sens) return py::make_tuple(q, r, sm);
    return py::make_tuple(q, r);
  };
  if (tn == npy_type_num<float>()) return go(float{});
  return go(double{});
}

/// numpy's bitgen_t (numpy/random/bitgen.h: "must match the declaration in
/// numpy/random/<any>.pxd"), the C interface every numpy BitGenerator
/// exposes through its `capsule` attribute (a PyCapsule named "BitGenerator").
struct NumpyBitGen {
  void* state;
  std::uint64_t (*next_uint64)(void* st);
  std::uint32_t (*next_uint32)(void* st);
  double (*next_double)(void* st);
  std::uint64_t (*next_raw)(void* st);
};

/// An interned attribute name, made once (never freed: no destructor at exit).
PyObject* interned(const char* s) {
  PyObject* r = PyUnicode_InternFromString(s);
  if (!r) throw py::error_already_set();
  return r;
}

py::object getattr_interned(py::handle obj, PyObject* name) {
  PyObject* r = PyObject_GetAttr(obj.ptr(), name);
  if (!r) throw py::error_already_set();
  return py::reinterpret_steal<py::object>(r);
}

/// random_quat() of one float64 rotation from a numpy Generator `gen`:
/// exactly what gen.random(3) draws (numpy fills float64 uniforms with the
/// bit generator's next_double, one after the other, holding its lock), then
/// the quaternion of _quat_from_uniforms, without the Python-level call of
/// gen.random (two thirds of the N = 1 cost).
py::object random_quat_one(py::handle gen) {
  static PyObject* const s_bitgen = interned("bit_generator");
  static PyObject* const s_capsule = interned("capsule");
  static PyObject* const s_lock = interned("lock");
  static PyObject* const s_acquire = interned("acquire");
  static PyObject* const s_release = interned("release");
  const py::object bg = getattr_interned(gen, s_bitgen);
  const py::object cap = getattr_interned(bg, s_capsule);
  auto* bitgen = static_cast<NumpyBitGen*>(PyCapsule_GetPointer(cap.ptr(), "BitGenerator"));
  if (!bitgen) throw py::error_already_set();
  const py::object lock = getattr_interned(bg, s_lock);
  PyObject* r = PyObject_CallMethodNoArgs(lock.ptr(), s_acquire);
  if (!r) throw py::error_already_set();
  Py_DECREF(r);
  double u[3];
  for (double& x : u) x = bitgen->next_double(bitgen->state);
  r = PyObject_CallMethodNoArgs(lock.ptr(), s_release);
  if (!r) throw py::error_already_set();
  Py_DECREF(r);
  py::array o = new_array(npy_type_num<double>(), Shape{4});
  double* op = static_cast<double*>(o.mutable_data());
  const double* up = u;
  auto kernel = [&] { kb::quat_from_uniforms(up, op, 1); };
  simd::call(kernel);
  return std::move(o);
}

py::object quat_from_uniforms(py::handle u, py::handle out) {
  Batch<1> b("random_quat", {{{u, "u", {3}}}});
  return b.run(out, {4}, "", [](auto* o, const auto& in, const auto&, index_t n) {
    kb::quat_from_uniforms(in[0], o, n);
    return BatchStatus{};
  });
}

}  // namespace

void bind_statistics(py::module_& m) {
  using py::arg;
  const auto none = py::none();
  m.def("_quat_mean_sums", &quat_mean_sums, arg("q"), arg("weights") = none);
  m.def("_quat_mean_finish", &quat_mean_finish, arg("sums"), arg("out") = none);
  m.def("_align_vectors_sums", &align_vectors_sums, arg("a"), arg("b"), arg("weights") = none);
  m.def("_align_vectors_finish", &align_vectors_finish, arg("sums"),
        arg("return_sensitivity") = false);
  m.def("_align_vectors_rssd", &align_vectors_rssd, arg("a"), arg("b"), arg("weights"),
        arg("q"));
  m.def("_quat_mean_one", &quat_mean_one, arg("q"));
  m.def("_align_sums_ok", &align_sums_ok_py, arg("sums"), arg("return_sensitivity"));
  m.def("_quat_mean_sums_ok", &quat_mean_sums_ok_py, arg("sums"));
  m.def("_align_vectors_one", &align_vectors_one, arg("a"), arg("b"),
        arg("return_sensitivity") = false);
  m.def("_random_quat_one", &random_quat_one, arg("gen"));
  m.def("_quat_from_uniforms", &quat_from_uniforms, arg("u"), arg("out") = none);
  m.attr("_QUAT_MEAN_SUMS") = eigrot::kQuatMeanSums;
  m.attr("_ALIGN_SUMS") = eigrot::kAlignSums;
}

}  // namespace eigrot_py
