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
//
// Speed: a call on one rotation costs a few hundred nanoseconds, nearly all
// of it CPython and numpy object handling. The hot path therefore does no heap
// allocation of its own (shapes live in fixed-size inline buffers, see
// SmallShape), reads array metadata straight from the numpy structs, takes
// inputs that already are C-contiguous, aligned, native-endian arrays of the
// right dtype as they are (no PyArray_FromAny round trip), creates the output
// with one PyArray_NewFromDescr, and releases the GIL only for batches big
// enough for that to matter (kGilReleaseMin). The slow cases (conversion,
// broadcasting copies, aliasing, errors) go through the general code.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <initializer_list>
#include <stdexcept>
#include <cstdint>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "eigrot/batch/block.hpp"  // Streaming, BlockWriter
#include "eigrot/types.hpp"
#include "simd.hpp"

namespace eigrot_py {

namespace py = pybind11;
using shape_t = std::vector<py::ssize_t>;

/// A shape with inline storage for up to `Cap` dimensions: the call path
/// builds and compares shapes without touching the heap. Converts to and
/// from shape_t (used by error messages).
template <int Cap>
class SmallShape {
 public:
  SmallShape() noexcept = default;
  SmallShape(std::initializer_list<py::ssize_t> l) { assign(l.begin(), l.end()); }
  SmallShape(const shape_t& v) { assign(v.data(), v.data() + v.size()); }  // NOLINT
  SmallShape(const py::ssize_t* b, const py::ssize_t* e) { assign(b, e); }
  template <int C2>
  SmallShape(const SmallShape<C2>& o) {  // NOLINT
    assign(o.begin(), o.end());
  }
  SmallShape(const SmallShape& o) noexcept { copy_from(o); }
  SmallShape& operator=(const SmallShape& o) noexcept {
    copy_from(o);
    return *this;
  }

  void assign(const py::ssize_t* b, const py::ssize_t* e) {
    if (e - b > Cap) throw std::length_error("eigrot: too many dimensions");
    n_ = static_cast<int>(e - b);
    for (int k = 0; k < n_; ++k) d_[k] = b[k];
  }
  void push_back(py::ssize_t v) {
    if (n_ == Cap) throw std::length_error("eigrot: too many dimensions");
    d_[n_++] = v;
  }
  std::size_t size() const noexcept { return static_cast<std::size_t>(n_); }
  bool empty() const noexcept { return n_ == 0; }
  py::ssize_t operator[](std::size_t k) const noexcept { return d_[k]; }
  py::ssize_t& operator[](std::size_t k) noexcept { return d_[k]; }
  const py::ssize_t* begin() const noexcept { return d_; }
  const py::ssize_t* end() const noexcept { return d_ + n_; }
  const py::ssize_t* data() const noexcept { return d_; }
  py::ssize_t prod() const noexcept {
    py::ssize_t p = 1;
    for (int k = 0; k < n_; ++k) p *= d_[k];
    return p;
  }
  operator shape_t() const { return shape_t(begin(), end()); }  // NOLINT
  template <int C2>
  bool operator==(const SmallShape<C2>& o) const noexcept {
    if (size() != o.size()) return false;
    for (std::size_t k = 0; k < size(); ++k)
      if (d_[k] != o[k]) return false;
    return true;
  }

 private:
  void copy_from(const SmallShape& o) noexcept {
    n_ = o.n_;
    for (int k = 0; k < n_; ++k) d_[k] = o.d_[k];
  }
  int n_ = 0;
  py::ssize_t d_[static_cast<std::size_t>(Cap)];  // only the first n_ are set
};

/// A py::array that holds nothing. (pybind11's default constructor
/// `py::array()` allocates an empty numpy array: several per call when used
/// for members, which cost more than the kernel itself.)
inline py::array null_array() noexcept {
  return py::reinterpret_steal<py::array>(py::handle());
}
template <std::size_t K, std::size_t... I>
std::array<py::array, K> null_arrays(std::index_sequence<I...>) noexcept {
  return {{(static_cast<void>(I), null_array())...}};
}
template <std::size_t K>
std::array<py::array, K> null_arrays() noexcept {
  return null_arrays<K>(std::make_index_sequence<K>{});
}

/// The trailing ("core") shape of an argument or output: (3, 3), (4,), ().
using Core = SmallShape<4>;
/// Any array shape (numpy 2 allows up to 64 dimensions, numpy 1 32).
using Shape = SmallShape<64>;

/// Batches smaller than this run with the GIL held: releasing and re-taking
/// it costs more than such a kernel (tens of nanoseconds per element at the
/// most), and no other thread could do anything useful in between.
inline constexpr py::ssize_t kGilReleaseMin = 256;

std::string shape_str(const shape_t& s);
/// "(..., 3, 3)" for core {3, 3}; "(...)" for a scalar core.
std::string core_str(const shape_t& core);
std::string index_str(py::ssize_t flat, const shape_t& batch);

/// One argument of a batched function: the Python object, its name in the
/// signature and the trailing shape it must end with.
struct In {
  py::handle obj;
  const char* name;
  Core core;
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
  shape_t batch_shape() const { return batch_; }
  py::ssize_t size() const noexcept { return n_; }
  const char* fn() const noexcept { return fn_; }

  /// Run a kernel with one output of core shape `out_core`.
  /// `kernel(T* out, const std::array<const T*, K>& in,
  ///         const std::array<index_t, K>& step, index_t n) -> BatchStatus`
  /// runs without the GIL. A non-empty status raises ValueError with
  /// `what` ("zero-norm quaternion in 'q'") in its message.
  template <class F>
  py::object run(py::handle out, const Core& out_core, const char* what, F&& kernel);

  /// Same with two outputs (no out=): `kernel(T* o1, T* o2, in, step, n)`.
  template <class F>
  py::tuple run2(const Core& core1, const Core& core2, const char* what, F&& kernel);

  /// One output of dtype bool (is_rotation_matrix): `kernel(bool*, in, step, n)`.
  template <class F>
  py::object run_bool(py::handle out, const Core& out_core, F&& kernel);

  /// Raise the ValueError for a failed status (also for custom use).
  [[noreturn]] void fail(const eigrot::BatchStatus& st, const char* what) const;

  template <class T>
  void prepare();

  template <class T>
  const T* ptr(std::size_t i) const noexcept {
    if (scalar_[i]) {
      if constexpr (std::is_same<T, float>::value) return &scalar_f_[i];
      else return &scalar_d_[i];
    }
    return static_cast<const T*>(conv_[i].data());
  }
  eigrot::index_t step(std::size_t i) const noexcept { return step_[i]; }

 private:
  Shape full_shape(const Core& core) const;
  py::array make_output(py::handle out, const Core& core, int type_num) const;
  template <class T>
  void unalias(const py::array& out);

  const char* fn_;
  std::array<const char*, K> names_{};
  std::array<Core, K> cores_;
  std::array<py::array, K> arr_ = null_arrays<K>();
  std::array<py::array, K> conv_ = null_arrays<K>();
  std::array<Shape, K> batches_;
  std::array<eigrot::index_t, K> step_{};
  // A Python float (or an int below 2^53) for a scalar argument: held here,
  // no 0-d array made (np.asarray of a float costs more than an N = 1 kernel).
  std::array<py::handle, K> objs_{};
  std::array<bool, K> scalar_{};
  std::array<double, K> scalar_d_{};
  std::array<float, K> scalar_f_{};
  Shape batch_;
  py::ssize_t n_ = 0;
  bool f32_ = false;
};

// ------------------------------------------------------------------------
// Helpers shared by all bindings (defined in module.cpp).

/// The value of a boolean keyword (check, passive): True, False, a numpy
/// bool, 0 or 1; anything else is a TypeError naming the function and the
/// argument (pybind11's bool would take None as False: check=None must not
/// switch the rotation test off).
bool flag_arg(py::handle value, const char* fn, const char* arg);

/// Thrown by to_array for a lazy (dask) array argument; registered as
/// eigrot._core.LazyArrayInput (a TypeError), which the Python functions catch
/// to build a lazy result (python/eigrot/_lazy.py).
class LazyArrayInput : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// np.asarray(obj) with a clear error for ragged input; TypeError for
/// complex, object, string and other non-real dtypes; LazyArrayInput for dask arrays.
py::array to_array(py::handle obj, const char* fn, const char* arg, Precision& prec);
/// Copy/convert to a C-contiguous, aligned, native-endian array of dtype `dt`
/// (no copy when it already is one).
py::array to_contiguous(const py::array& a, const py::dtype& dt);
/// np.broadcast_to(a, shape) followed by a contiguous copy of dtype `dt`.
py::array broadcast_copy(const py::array& a, const shape_t& shape, const py::dtype& dt);
/// Broadcast batch shapes; raises ValueError naming the arguments.
shape_t broadcast_shapes(const char* fn, const std::vector<std::pair<const char*, shape_t>>& b);
/// The same for fixed-size shapes, without heap allocation unless it fails.
Shape broadcast_shapes(const char* fn, const char* const* names, const Shape* shapes,
                       std::size_t k);
/// The ValueError for an argument whose trailing shape is not `core`.
[[noreturn]] void fail_core_shape(const char* fn, const char* arg, const Core& core,
                                  const py::array& a);
/// numpy type number of T (NPY_FLOAT or NPY_DOUBLE).
template <class T>
constexpr int npy_type_num() noexcept {
  return std::is_same<T, float>::value ? py::detail::npy_api::NPY_FLOAT_
                                       : py::detail::npy_api::NPY_DOUBLE_;
}
/// True when `a` can be handed to a kernel as it is: an exact ndarray of
/// type `type_num`, native byte order, C-contiguous and aligned.
inline bool kernel_ready(const py::array& a, int type_num) noexcept {
  const auto* p = py::detail::array_proxy(a.ptr());
  const auto* d = py::detail::array_descriptor_proxy(p->descr);
  constexpr int need =
      py::detail::npy_api::NPY_ARRAY_C_CONTIGUOUS_ | py::detail::npy_api::NPY_ARRAY_ALIGNED_;
  return Py_TYPE(a.ptr()) == py::detail::npy_api::get().PyArray_Type_ &&
         d->type_num == type_num && (d->byteorder == '=' || d->byteorder == '|') &&
         (p->flags & need) == need;
}
/// A new uninitialised C-contiguous array of type `type_num` and shape `shape`.
py::array new_array(int type_num, const Shape& shape);
/// Prepare an output the bindings allocated themselves (`bytes` at `p`) for
/// the kernel and return the streaming policy for it. A large new output's
/// pages are not there yet: each first touch faults, and the OS zeroes the
/// page, which leaves it in the cache, where a streaming store
/// (eigrot::batch::detail::BlockWriter) must evict it again (quat_to_matrix
/// into a new 72 MB output: 17 ns per rotation with plain stores, 29 with
/// streaming). And memory the allocator hands back from an earlier use
/// (glibc does for requests up to its dynamic mmap threshold, at most
/// 32 MiB, and for any that fit a free heap chunk) is resident and takes
/// streaming stores as well as an out= array does (quat_inverse into a
/// reused 32 MB output: 5.2 ns plain, 3.3 streaming). So outputs of at least
/// BlockWriter::kStreamBytes are populated first, on Linux >= 5.14 by one
/// madvise(MADV_POPULATE_WRITE) (a few microseconds for pages already there;
/// for new ones cheaper than faulting them one by one), and then streamed
/// (`automatic`); where that is not available, plain stores (`off`).
/// Smaller outputs: `automatic` (BlockWriter does not stream them). Call
/// without the GIL: it may take milliseconds.
eigrot::batch::Streaming fresh_output_streaming(void* p, std::size_t bytes) noexcept;
/// Validate a user-provided out= array.
void check_out(const char* fn, const py::array& out, const shape_t& shape, const py::dtype& dt);
/// The same against a fixed-size shape; fast when everything matches.
void check_out(const char* fn, const py::array& out, const Shape& shape, int type_num);
/// True when the byte ranges of two arrays overlap.
bool overlaps(const py::array& a, const py::array& b);

/// The ValueError text for a matrix that is clearly no rotation.
inline constexpr const char* kNotRotation =
    "argument 'M' is not a rotation matrix (M M^T - I or cof(M) - M exceeds 1e-4, e.g. a "
    "reflection, a scaled matrix or garbage; pass check=False to convert it anyway)";

/// True, with its value in `v`, for an exact Python float, or an exact int
/// of magnitude at most 2^53 (exactly a double, so every cast numpy would
/// make of it gives the same number): what a scalar argument (an angle, a
/// parameter t) usually is. Everything else goes through to_array.
inline bool python_scalar(PyObject* obj, double& v) noexcept {
  if (PyFloat_CheckExact(obj)) {
    v = PyFloat_AS_DOUBLE(obj);
    return true;
  }
  if (PyLong_CheckExact(obj)) {
    int overflow = 0;
    const long long x = PyLong_AsLongLongAndOverflow(obj, &overflow);
    if (overflow || (x == -1 && PyErr_Occurred())) {
      PyErr_Clear();
      return false;
    }
    constexpr long long lim = 1LL << 53;
    if (x > lim || x < -lim) return false;
    v = static_cast<double>(x);
    return true;
  }
  return false;
}

/// A numpy scalar (numpy.float64 / numpy.float32) of the value at `p`, as
/// indexing a 0-d array with () gives, without the array.
template <class T>
py::object numpy_scalar(const T* p) {
  const auto& api = py::detail::npy_api::get();
  PyObject* descr = api.PyArray_DescrFromType_(npy_type_num<T>());
  if (!descr) throw py::error_already_set();
  PyObject* r = api.PyArray_Scalar_(const_cast<T*>(p), descr, nullptr);
  Py_DECREF(descr);
  if (!r) throw py::error_already_set();
  return py::reinterpret_steal<py::object>(r);
}

// ------------------------------------------------------------------------
// Implementation of the template.

template <std::size_t K>
Batch<K>::Batch(const char* fn, const std::array<In, K>& ins) : fn_(fn) {
  bool any_f64 = false, any_f32 = false;
  for (std::size_t i = 0; i < K; ++i) {
    names_[i] = ins[i].name;
    cores_[i] = ins[i].core;
    objs_[i] = ins[i].obj;
    if (cores_[i].empty() && python_scalar(ins[i].obj.ptr(), scalar_d_[i])) {
      // weak precision (NEP 50), no batch dimensions: as np.asarray would give
      scalar_[i] = true;
      continue;
    }
    Precision p = Precision::f64;
    arr_[i] = to_array(ins[i].obj, fn, ins[i].name, p);
    any_f64 |= p == Precision::f64;
    any_f32 |= p == Precision::f32;
    const auto* ap = py::detail::array_proxy(arr_[i].ptr());
    const auto nd = static_cast<std::size_t>(ap->nd);
    const std::size_t nc = cores_[i].size();
    bool ok = nd >= nc;
    for (std::size_t k = 0; ok && k < nc; ++k) ok = ap->dimensions[nd - nc + k] == cores_[i][k];
    if (!ok) fail_core_shape(fn, ins[i].name, cores_[i], arr_[i]);
    batches_[i].assign(ap->dimensions, ap->dimensions + (nd - nc));
  }
  f32_ = any_f32 && !any_f64;
  if (K == 1) {
    batch_ = batches_[0];
  } else {
    batch_ = broadcast_shapes(fn, names_.data(), batches_.data(), K);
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
Shape Batch<K>::full_shape(const Core& core) const {
  Shape s = batch_;
  for (auto d : core) s.push_back(d);
  return s;
}

template <std::size_t K>
template <class T>
void Batch<K>::prepare() {
  constexpr int tn = npy_type_num<T>();
  for (std::size_t i = 0; i < K; ++i) {
    if (scalar_[i]) {
      step_[i] = 0;
      if constexpr (!std::is_same<T, float>::value) continue;
      const double v = scalar_d_[i];
      if (!(std::abs(v) > static_cast<double>(std::numeric_limits<float>::max())) ||
          std::isinf(v)) {
        scalar_f_[i] = static_cast<float>(v);
        continue;
      }
      // Overflows float32: numpy's cast (and its RuntimeWarning) as before.
      scalar_[i] = false;
      Precision p = Precision::f64;
      arr_[i] = to_array(objs_[i], fn_, names_[i], p);
    }
    const py::ssize_t core_size = cores_[i].prod();
    const py::ssize_t nb = batches_[i].prod();
    const bool ready = kernel_ready(arr_[i], tn);
    if (nb == n_) {
      // Same number of elements as the broadcast batch: its shape is the
      // batch shape up to leading 1s, so the layout is the same.
      conv_[i] = ready ? arr_[i] : to_contiguous(arr_[i], py::dtype::of<T>());
      step_[i] = static_cast<eigrot::index_t>(core_size);
    } else if (nb == 1) {
      conv_[i] = ready ? arr_[i] : to_contiguous(arr_[i], py::dtype::of<T>());
      step_[i] = 0;
    } else {
      conv_[i] = broadcast_copy(arr_[i], shape_t(full_shape(cores_[i])), py::dtype::of<T>());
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
    if (scalar_[i] || !overlaps(conv_[i], out)) continue;
    const bool same = conv_[i].data() == out.data() && step_[i] == out_elem;
    if (!same) {
      conv_[i] = py::array(conv_[i].dtype(),
                           shape_t(conv_[i].shape(), conv_[i].shape() + conv_[i].ndim()),
                           conv_[i].data());  // copy
    }
  }
}

template <std::size_t K>
py::array Batch<K>::make_output(py::handle out, const Core& core, int type_num) const {
  const Shape shape = full_shape(core);
  if (out.is_none()) return new_array(type_num, shape);
  if (!py::isinstance<py::array>(out))
    throw py::value_error(std::string(fn_) + ": out= must be a numpy.ndarray, got " +
                          std::string(py::str(py::type::handle_of(out).attr("__name__"))));
  auto a = py::reinterpret_borrow<py::array>(out);
  check_out(fn_, a, shape, type_num);
  return a;
}

template <std::size_t K>
void Batch<K>::fail(const eigrot::BatchStatus& st, const char* what) const {
  std::string msg = std::string(fn_) + ": " + what + " (" + std::to_string(st.count) + " of " +
                    std::to_string(n_) + ", first at index " +
                    index_str(st.first, shape_t(batch_)) + ")";
  throw py::value_error(msg);
}

template <std::size_t K>
template <class F>
py::object Batch<K>::run(py::handle out, const Core& out_core, const char* what,
                         F&& kernel) {
  auto go = [&](auto tag) -> py::object {
    using T = decltype(tag);
    prepare<T>();
    if (batch_.empty() && out.is_none() && out_core.empty()) {
      // A single scalar result (e.g. quat_angle of one pair): a numpy scalar,
      // computed into a local, no 0-d array (n_ is 1).
      std::array<const T*, K> in{};
      for (std::size_t i = 0; i < K; ++i) in[i] = ptr<T>(i);
      alignas(64) T res[8] = {};
      T* rp = res;
      eigrot::index_t one = 1;
      const eigrot::BatchStatus st = simd::call(kernel, rp, in, step_, one);
      if (st) fail(st, what);
      return numpy_scalar<T>(rp);
    }
    py::array o = make_output(out, out_core, npy_type_num<T>());
    if (!out.is_none()) unalias<T>(o);
    std::array<const T*, K> in{};
    for (std::size_t i = 0; i < K; ++i) in[i] = ptr<T>(i);
    T* op = static_cast<T*>(o.mutable_data());
    eigrot::BatchStatus st;
    const auto n = static_cast<eigrot::index_t>(n_);
    const auto bytes = static_cast<std::size_t>(o.nbytes());
    if (n_ >= kGilReleaseMin) {
      py::gil_scoped_release nogil;
      const eigrot::batch::StreamingScope streaming(
          out.is_none() ? fresh_output_streaming(op, bytes) : eigrot::batch::Streaming::automatic);
      st = simd::call(kernel, op, in, step_, n);
    } else if (n_ > 0) {
      st = simd::call(kernel, op, in, step_, n);
    }
    if (st) fail(st, what);
    return std::move(o);
  };
  if (f32_) return go(float{});
  return go(double{});
}

template <std::size_t K>
template <class F>
py::tuple Batch<K>::run2(const Core& core1, const Core& core2, const char* what,
                         F&& kernel) {
  auto go = [&](auto tag) -> py::tuple {
    using T = decltype(tag);
    prepare<T>();
    py::array o1 = new_array(npy_type_num<T>(), full_shape(core1));
    py::array o2 = new_array(npy_type_num<T>(), full_shape(core2));
    std::array<const T*, K> in{};
    for (std::size_t i = 0; i < K; ++i) in[i] = ptr<T>(i);
    eigrot::BatchStatus st;
    T* p1 = static_cast<T*>(o1.mutable_data());
    T* p2 = static_cast<T*>(o2.mutable_data());
    const auto n = static_cast<eigrot::index_t>(n_);
    const auto bytes1 = static_cast<std::size_t>(o1.nbytes());
    const auto bytes2 = static_cast<std::size_t>(o2.nbytes());
    if (n_ >= kGilReleaseMin) {
      py::gil_scoped_release nogil;
      // the policy is per thread, not per output: streaming where both allow it
      const bool ok1 = fresh_output_streaming(p1, bytes1) == eigrot::batch::Streaming::automatic;
      const bool ok2 = fresh_output_streaming(p2, bytes2) == eigrot::batch::Streaming::automatic;
      const eigrot::batch::StreamingScope streaming(ok1 && ok2 ? eigrot::batch::Streaming::automatic
                                                               : eigrot::batch::Streaming::off);
      st = simd::call(kernel, p1, p2, in, step_, n);
    } else if (n_ > 0) {
      st = simd::call(kernel, p1, p2, in, step_, n);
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
py::object Batch<K>::run_bool(py::handle out, const Core& out_core, F&& kernel) {
  auto go = [&](auto tag) -> py::object {
    using T = decltype(tag);
    prepare<T>();
    py::array o = make_output(out, out_core, py::detail::npy_api::NPY_BOOL_);
    if (!out.is_none()) unalias<T>(o);  // a bool out= viewing the input's bytes
    std::array<const T*, K> in{};
    for (std::size_t i = 0; i < K; ++i) in[i] = ptr<T>(i);
    bool* op = static_cast<bool*>(o.mutable_data());
    const auto n = static_cast<eigrot::index_t>(n_);
    if (n_ >= kGilReleaseMin) {
      py::gil_scoped_release nogil;
      simd::call(kernel, op, in, step_, n);
    } else if (n_ > 0) {
      simd::call(kernel, op, in, step_, n);
    }
    if (batch_.empty() && out.is_none() && out_core.empty()) return o[py::tuple()];
    return std::move(o);
  };
  if (f32_) return go(float{});
  return go(double{});
}

}  // namespace eigrot_py
