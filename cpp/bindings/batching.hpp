// batching.hpp - the one place where Python arguments become kernel inputs.
//
// Every binding goes through `Batch`: it turns each argument into an ndarray
// (np.asarray semantics), rejects non-numeric dtypes, checks the trailing
// ("core") shape, broadcasts the leading batch shapes as numpy does, picks
// float32 or float64, makes each input C-contiguous, aligned and native-endian
// (copying only when it is not), allocates or validates `out=`, protects
// against outputs that alias inputs, releases the GIL around the kernel and
// turns the kernel's BatchStatus into a ValueError that says how many
// elements failed and the first index.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "eigrot/types.hpp"

namespace eigrot_py {

namespace py = pybind11;
using shape_t = std::vector<py::ssize_t>;

std::string shape_str(const shape_t& s);
/// "(..., 3, 3)" for core {3, 3}; "(...)" for a scalar core.
std::string core_str(const shape_t& core);
std::string index_str(py::ssize_t flat, const shape_t& batch);

/// One argument of a batched function: the Python object, its name in the
/// signature and the trailing shape it must end with.
struct In {
  py::handle obj;
  const char* name;
  shape_t core;
};

/// Bits of the dtype decision for one argument.
enum class Precision { weak, f32, f64 };

/// The prepared inputs of a batched call. Construct, then call `run` with the
/// output core shapes and a generic kernel lambda.
template <std::size_t K>
class Batch {
 public:
  Batch(const char* fn, const std::array<In, K>& ins);

  bool is_f32() const noexcept { return f32_; }
  const shape_t& batch_shape() const noexcept { return batch_; }
  py::ssize_t size() const noexcept { return n_; }
  const char* fn() const noexcept { return fn_; }

  /// Run a kernel with one output of core shape `out_core`.
  /// `kernel(T* out, const std::array<const T*, K>& in,
  ///         const std::array<index_t, K>& step, index_t n) -> BatchStatus`
  /// runs without the GIL. A non-empty status raises ValueError with
  /// `what` ("zero-norm quaternion in 'q'") in its message.
  template <class F>
  py::object run(py::handle out, const shape_t& out_core, const char* what, F&& kernel);

  /// Same with two outputs (no out=): `kernel(T* o1, T* o2, in, step, n)`.
  template <class F>
  py::tuple run2(const shape_t& core1, const shape_t& core2, const char* what, F&& kernel);

  /// One output of dtype bool (is_rotation_matrix): `kernel(bool*, in, step, n)`.
  template <class F>
  py::object run_bool(py::handle out, const shape_t& out_core, F&& kernel);

  /// Raise the ValueError for a failed status (also for custom use).
  [[noreturn]] void fail(const eigrot::BatchStatus& st, const char* what) const;

  template <class T>
  void prepare(const std::vector<const void*>& out_ranges = {});

  template <class T>
  const T* ptr(std::size_t i) const noexcept {
    return static_cast<const T*>(conv_[i].data());
  }
  eigrot::index_t step(std::size_t i) const noexcept { return step_[i]; }

 private:
  shape_t full_shape(const shape_t& core) const;
  py::array make_output(py::handle out, const shape_t& core, const py::dtype& dt) const;
  template <class T>
  void unalias(const py::array& out);

  const char* fn_;
  std::array<const char*, K> names_{};
  std::array<shape_t, K> cores_{};
  std::array<py::array, K> arr_{};
  std::array<py::array, K> conv_{};
  std::array<shape_t, K> batches_{};
  std::array<eigrot::index_t, K> step_{};
  shape_t batch_;
  py::ssize_t n_ = 0;
  bool f32_ = false;
};

// ------------------------------------------------------------------------
// Helpers shared by all bindings (defined in module.cpp).

/// np.asarray(obj) with a clear error for ragged input; TypeError for
/// complex, object, string and other non-real dtypes.
py::array to_array(py::handle obj, const char* fn, const char* arg, Precision& prec);
/// Copy/convert to a C-contiguous, aligned, native-endian array of dtype `dt`
/// (no copy when it already is one).
py::array to_contiguous(const py::array& a, const py::dtype& dt);
/// np.broadcast_to(a, shape) followed by a contiguous copy.
py::array broadcast_copy(const py::array& a, const shape_t& shape, const py::dtype& dt);
/// Broadcast batch shapes; raises ValueError naming the arguments.
shape_t broadcast_shapes(const char* fn, const std::vector<std::pair<const char*, shape_t>>& b);
/// Validate a user-provided out= array.
void check_out(const char* fn, const py::array& out, const shape_t& shape, const py::dtype& dt);
/// True when the byte ranges of two arrays overlap.
bool overlaps(const py::array& a, const py::array& b);

/// The ValueError text for a matrix that is clearly no rotation.
inline constexpr const char* kNotRotation =
    "argument 'M' is not a rotation matrix (M M^T - I or cof(M) - M exceeds 1e-4, e.g. a "
    "reflection, a scaled matrix or garbage; pass check=False to convert it anyway)";

// ------------------------------------------------------------------------
// Implementation of the template.

template <std::size_t K>
Batch<K>::Batch(const char* fn, const std::array<In, K>& ins) : fn_(fn) {
  bool any_f64 = false, any_f32 = false;
  std::vector<std::pair<const char*, shape_t>> bs;
  bs.reserve(K);
  for (std::size_t i = 0; i < K; ++i) {
    names_[i] = ins[i].name;
    cores_[i] = ins[i].core;
    Precision p = Precision::f64;
    arr_[i] = to_array(ins[i].obj, fn, ins[i].name, p);
    any_f64 |= p == Precision::f64;
    any_f32 |= p == Precision::f32;
    const auto nd = static_cast<std::size_t>(arr_[i].ndim());
    const std::size_t nc = cores_[i].size();
    bool ok = nd >= nc;
    for (std::size_t k = 0; ok && k < nc; ++k)
      ok = arr_[i].shape(static_cast<py::ssize_t>(nd - nc + k)) == cores_[i][k];
    if (!ok) {
      shape_t got(arr_[i].shape(), arr_[i].shape() + nd);
      throw py::value_error(std::string(fn) + ": argument '" + ins[i].name +
                            "' must have shape " + core_str(cores_[i]) + ", got shape " +
                            shape_str(got));
    }
    batches_[i] = shape_t(arr_[i].shape(), arr_[i].shape() + (nd - nc));
    bs.emplace_back(ins[i].name, batches_[i]);
  }
  f32_ = any_f32 && !any_f64;
  if (K == 1) {
    batch_ = batches_[0];
  } else {
    batch_ = broadcast_shapes(fn, bs);
  }
  // Number of rotations, refusing batches whose element count overflows
  // (broadcast views such as np.broadcast_to(q, (2**40, 1, 4)) against
  // (1, 2**40, 4) cost no memory but their product does not fit an index).
  n_ = 1;
  bool empty = false;
  for (auto d : batch_) empty |= d == 0;
  if (!empty) {
    for (auto d : batch_) {
      if (d > std::numeric_limits<py::ssize_t>::max() / 16 / n_)
        throw py::value_error(std::string(fn) + ": the batch shape " + shape_str(batch_) +
                              " is too large");
      n_ *= d;
    }
  } else {
    n_ = 0;
  }
}

template <std::size_t K>
shape_t Batch<K>::full_shape(const shape_t& core) const {
  shape_t s = batch_;
  s.insert(s.end(), core.begin(), core.end());
  return s;
}

template <std::size_t K>
template <class T>
void Batch<K>::prepare(const std::vector<const void*>&) {
  const py::dtype dt = py::dtype::of<T>();
  for (std::size_t i = 0; i < K; ++i) {
    py::ssize_t core_size = 1;
    for (auto d : cores_[i]) core_size *= d;
    py::ssize_t nb = 1;
    for (auto d : batches_[i]) nb *= d;
    if (nb == n_) {
      // Same number of elements as the broadcast batch: its shape is the
      // batch shape up to leading 1s, so the layout is the same.
      conv_[i] = to_contiguous(arr_[i], dt);
      step_[i] = static_cast<eigrot::index_t>(core_size);
    } else if (nb == 1) {
      conv_[i] = to_contiguous(arr_[i], dt);
      step_[i] = 0;
    } else {
      conv_[i] = broadcast_copy(arr_[i], full_shape(cores_[i]), dt);
      step_[i] = static_cast<eigrot::index_t>(core_size);
    }
  }
}

template <std::size_t K>
template <class T>
void Batch<K>::unalias(const py::array& out) {
  // Kernels load an element fully before storing it, so an input that is
  // exactly the output (same start, same element size, full step) is safe.
  // Any other overlap would read already-written data: copy that input.
  py::ssize_t out_elem = 1;
  for (py::ssize_t k = static_cast<py::ssize_t>(batch_.size()); k < out.ndim(); ++k)
    out_elem *= out.shape(k);
  for (std::size_t i = 0; i < K; ++i) {
    if (!overlaps(conv_[i], out)) continue;
    const bool same = conv_[i].data() == out.data() && step_[i] == out_elem;
    if (!same) {
      conv_[i] = py::array(conv_[i].dtype(),
                           shape_t(conv_[i].shape(), conv_[i].shape() + conv_[i].ndim()),
                           conv_[i].data());  // copy
    }
  }
}

template <std::size_t K>
py::array Batch<K>::make_output(py::handle out, const shape_t& core, const py::dtype& dt) const {
  const shape_t shape = full_shape(core);
  if (out.is_none()) return py::array(dt, shape);
  if (!py::isinstance<py::array>(out))
    throw py::value_error(std::string(fn_) + ": out= must be a numpy.ndarray, got " +
                          std::string(py::str(py::type::handle_of(out).attr("__name__"))));
  auto a = py::reinterpret_borrow<py::array>(out);
  check_out(fn_, a, shape, dt);
  return a;
}

template <std::size_t K>
void Batch<K>::fail(const eigrot::BatchStatus& st, const char* what) const {
  std::string msg = std::string(fn_) + ": " + what + " (" + std::to_string(st.count) + " of " +
                    std::to_string(n_) + ", first at index " + index_str(st.first, batch_) + ")";
  throw py::value_error(msg);
}

template <std::size_t K>
template <class F>
py::object Batch<K>::run(py::handle out, const shape_t& out_core, const char* what,
                         F&& kernel) {
  auto go = [&](auto tag) -> py::object {
    using T = decltype(tag);
    prepare<T>();
    py::array o = make_output(out, out_core, py::dtype::of<T>());
    unalias<T>(o);
    std::array<const T*, K> in{};
    for (std::size_t i = 0; i < K; ++i) in[i] = ptr<T>(i);
    T* op = static_cast<T*>(o.mutable_data());
    eigrot::BatchStatus st;
    if (n_ > 0) {
      py::gil_scoped_release nogil;
      st = kernel(op, in, step_, static_cast<eigrot::index_t>(n_));
    }
    if (st) fail(st, what);
    if (batch_.empty() && out.is_none() && out_core.empty()) {
      // A single scalar result (e.g. quat_norm of one quaternion): a numpy scalar.
      return o[py::tuple()];
    }
    return std::move(o);
  };
  if (f32_) return go(float{});
  return go(double{});
}

template <std::size_t K>
template <class F>
py::tuple Batch<K>::run2(const shape_t& core1, const shape_t& core2, const char* what,
                         F&& kernel) {
  auto go = [&](auto tag) -> py::tuple {
    using T = decltype(tag);
    prepare<T>();
    py::array o1(py::dtype::of<T>(), full_shape(core1));
    py::array o2(py::dtype::of<T>(), full_shape(core2));
    std::array<const T*, K> in{};
    for (std::size_t i = 0; i < K; ++i) in[i] = ptr<T>(i);
    eigrot::BatchStatus st;
    if (n_ > 0) {
      py::gil_scoped_release nogil;
      st = kernel(static_cast<T*>(o1.mutable_data()), static_cast<T*>(o2.mutable_data()), in,
                  step_, static_cast<eigrot::index_t>(n_));
    }
    if (st) fail(st, what);
    py::object r2 = core2.empty() && batch_.empty() ? py::object(o2[py::tuple()]) : py::object(o2);
    return py::make_tuple(o1, r2);
  };
  if (f32_) return go(float{});
  return go(double{});
}

template <std::size_t K>
template <class F>
py::object Batch<K>::run_bool(py::handle out, const shape_t& out_core, F&& kernel) {
  auto go = [&](auto tag) -> py::object {
    using T = decltype(tag);
    prepare<T>();
    py::array o = make_output(out, out_core, py::dtype::of<bool>());
    unalias<T>(o);  // a bool out= viewing the input's bytes must not corrupt it
    std::array<const T*, K> in{};
    for (std::size_t i = 0; i < K; ++i) in[i] = ptr<T>(i);
    bool* op = static_cast<bool*>(o.mutable_data());
    if (n_ > 0) {
      py::gil_scoped_release nogil;
      kernel(op, in, step_, static_cast<eigrot::index_t>(n_));
    }
    if (batch_.empty() && out.is_none() && out_core.empty()) return o[py::tuple()];
    return std::move(o);
  };
  if (f32_) return go(float{});
  return go(double{});
}

// Registration functions, one per topic (bind_<topic>.cpp).
void bind_quaternion(py::module_& m);
void bind_axis_angle(py::module_& m);
void bind_matrix(py::module_& m);
void bind_euler(py::module_& m);

}  // namespace eigrot_py
