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
  m.def("_quat_from_uniforms", &quat_from_uniforms, arg("u"), arg("out") = none);
  m.attr("_QUAT_MEAN_SUMS") = eigrot::kQuatMeanSums;
  m.attr("_ALIGN_SUMS") = eigrot::kAlignSums;
}

}  // namespace eigrot_py
