// module.cpp - the extension module eigrot._core and the shared helpers of
// batching.hpp. The topic files (bind_*.cpp) register the functions.
#include <pybind11/pybind11.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>

#if defined(__linux__)
#include <sys/mman.h>
#include <unistd.h>
#endif

#include "batching.hpp"
#include "eigrot/version.hpp"

namespace eigrot_py {

std::string shape_str(const shape_t& s) {
  std::ostringstream os;
  os << '(';
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (i) os << ", ";
    os << s[i];
  }
  if (s.size() == 1) os << ',';
  os << ')';
  return os.str();
}

std::string core_str(const shape_t& core) {
  std::ostringstream os;
  os << "(...";
  for (auto d : core) os << ", " << d;
  os << ')';
  return os.str();
}

std::string index_str(py::ssize_t flat, const shape_t& batch) {
  if (batch.empty()) return "()";
  shape_t idx(batch.size());
  for (std::size_t k = batch.size(); k-- > 0;) {
    idx[k] = flat % batch[k];
    flat /= batch[k];
  }
  return shape_str(idx);
}

namespace {
const auto& api() { return py::detail::npy_api::get(); }

std::string type_name(py::handle obj) {
  return py::str(py::type::handle_of(obj).attr("__name__"));
}
}  // namespace

bool flag_arg(py::handle value, const char* fn, const char* arg) {
  if (value.ptr() == Py_True) return true;
  if (value.ptr() == Py_False) return false;
  // numpy's bool scalar (named numpy.bool in numpy 2, numpy.bool_ before)
  const char* type = Py_TYPE(value.ptr())->tp_name;
  if (std::strcmp(type, "numpy.bool") == 0 || std::strcmp(type, "numpy.bool_") == 0)
    return PyObject_IsTrue(value.ptr()) == 1;
  if (PyLong_CheckExact(value.ptr())) {  // 0 and 1 are unambiguous too
    const long v = PyLong_AsLong(value.ptr());
    if (v == 0 || v == 1) return v == 1;
    PyErr_Clear();  // (an int too large for long)
  }
  throw py::type_error(std::string(fn) + ": argument '" + arg + "' must be True or False, got " +
                       std::string(py::repr(value)));
}

py::array to_array(py::handle obj, const char* fn, const char* arg, Precision& prec) {
  if (Py_TYPE(obj.ptr()) == api().PyArray_Type_) {
    // An exact float64 / float32 ndarray (the common case): the decision below
    // from the descriptor's type number, without the dtype object.
    const int tn = py::detail::array_descriptor_proxy(py::detail::array_proxy(obj.ptr())->descr)
                       ->type_num;
    if (tn == py::detail::npy_api::NPY_DOUBLE_ || tn == py::detail::npy_api::NPY_FLOAT_) {
      prec = tn == py::detail::npy_api::NPY_DOUBLE_ ? Precision::f64 : Precision::f32;
      return py::reinterpret_borrow<py::array>(obj);
    }
  }
  py::array a = null_array();
  const bool is_array = py::isinstance<py::array>(obj);
  if (is_array) {
    a = py::reinterpret_borrow<py::array>(obj);
  } else {
    if (obj.is_none())
      throw py::type_error(std::string(fn) + ": argument '" + arg +
                           "' must be an array of real numbers, got None");
    if (py::isinstance<py::str>(obj) || py::isinstance<py::bytes>(obj))
      throw py::type_error(std::string(fn) + ": argument '" + arg +
                           "' must be an array of real numbers, got a string");
    // A lazy (dask) array: np.asarray would compute it here, whole, on this
    // machine. Raise LazyArrayInput instead; the Python function catches it
    // and builds the lazy result chunk by chunk (python/eigrot/_lazy.py).
    // Only this slow path pays for the test (kernel-ready ndarrays never get here).
    if (!PyFloat_Check(obj.ptr()) && !PyLong_Check(obj.ptr()) &&
        PyObject_HasAttrString(obj.ptr(), "__dask_graph__"))
      throw LazyArrayInput(std::string(fn) + ": argument '" + arg +
                           "' is a dask array; this call cannot take lazy arrays");
    PyObject* r = api().PyArray_FromAny_(obj.ptr(), nullptr, 0, 0, 0, nullptr);
    if (!r) {
      py::error_already_set e;
      throw py::value_error(std::string(fn) + ": argument '" + arg +
                            "' could not be read as an array (" + type_name(obj) +
                            "): " + std::string(py::str(e.value())));
    }
    a = py::reinterpret_steal<py::array>(r);
  }
  const py::dtype dt = a.dtype();
  const char kind = dt.kind();
  switch (kind) {
    case 'f':
      prec = dt.itemsize() <= 4 ? Precision::f32 : Precision::f64;
      break;
    case 'i':
    case 'u':
    case 'b':
      prec = Precision::f64;
      break;
    default:
      throw py::type_error(std::string(fn) + ": argument '" + arg +
                           "' must be an array of real numbers, got dtype " +
                           std::string(py::str(dt)));
  }
  // Python scalars (float, int) do not decide the precision: with NEP 50,
  // angle=0.5 next to a float32 array keeps float32.
  if (!is_array && (PyFloat_Check(obj.ptr()) || PyLong_Check(obj.ptr())))
    prec = Precision::weak;
  return a;
}

py::array to_contiguous(const py::array& a, const py::dtype& dt) {
  const int flags = py::detail::npy_api::NPY_ARRAY_C_CONTIGUOUS_ |
                    py::detail::npy_api::NPY_ARRAY_ALIGNED_ |
                    py::detail::npy_api::NPY_ARRAY_FORCECAST_ |
                    py::detail::npy_api::NPY_ARRAY_ENSUREARRAY_;
  // PyArray_FromAny steals a reference to the descriptor.
  PyObject* r = api().PyArray_FromAny_(a.ptr(), dt.inc_ref().ptr(), 0, 0, flags, nullptr);
  if (!r) throw py::error_already_set();
  return py::reinterpret_steal<py::array>(r);
}

py::array broadcast_copy(const py::array& a, const shape_t& shape, const py::dtype& dt) {
  // np.copyto(np.empty(shape, dt), a, casting="unsafe") in C: PyArray_CopyInto
  // broadcasts `a` to the destination and casts unsafely. (This used to call
  // numpy.broadcast_to and numpy.copyto through Python objects cached in
  // function-local statics, whose destructors ran after the interpreter had
  // finalised and aborted the process at exit.)
  PyObject* r = api().PyArray_NewFromDescr_(
      api().PyArray_Type_, dt.inc_ref().ptr(), static_cast<int>(shape.size()),
      const_cast<Py_intptr_t*>(reinterpret_cast<const Py_intptr_t*>(shape.data())), nullptr,
      nullptr, 0, nullptr);
  if (!r) throw py::error_already_set();
  auto c = py::reinterpret_steal<py::array>(r);
  if (api().PyArray_CopyInto_(c.ptr(), a.ptr()) < 0) throw py::error_already_set();
  return c;
}

shape_t broadcast_shapes(const char* fn,
                         const std::vector<std::pair<const char*, shape_t>>& b) {
  std::size_t nd = 0;
  for (const auto& p : b) nd = std::max(nd, p.second.size());
  shape_t out(nd, 1);
  for (const auto& p : b) {
    const std::size_t off = nd - p.second.size();
    for (std::size_t k = 0; k < p.second.size(); ++k) {
      const auto d = p.second[k];
      auto& o = out[off + k];
      if (d == o || d == 1) continue;
      if (o == 1) {
        o = d;
        continue;
      }
      std::string msg = std::string(fn) + ": the batch shapes of the arguments do not broadcast:";
      for (std::size_t j = 0; j < b.size(); ++j)
        msg += std::string(j ? "," : "") + " '" + b[j].first + "' " + shape_str(b[j].second);
      throw py::value_error(msg);
    }
  }
  return out;
}

Shape broadcast_shapes(const char* fn, const char* const* names, const Shape* shapes,
                       std::size_t k) {
  std::size_t nd = 0;
  for (std::size_t j = 0; j < k; ++j) nd = std::max(nd, shapes[j].size());
  Shape out;
  for (std::size_t d = 0; d < nd; ++d) out.push_back(1);
  for (std::size_t j = 0; j < k; ++j) {
    const std::size_t off = nd - shapes[j].size();
    for (std::size_t i = 0; i < shapes[j].size(); ++i) {
      const auto d = shapes[j][i];
      auto& o = out[off + i];
      if (d == o || d == 1) continue;
      if (o == 1) {
        o = d;
        continue;
      }
      // Mismatch: the general version builds the message.
      std::vector<std::pair<const char*, shape_t>> b;
      for (std::size_t m = 0; m < k; ++m) b.emplace_back(names[m], shape_t(shapes[m]));
      return broadcast_shapes(fn, b);  // throws
    }
  }
  return out;
}

void fail_core_shape(const char* fn, const char* arg, const Core& core, const py::array& a) {
  shape_t got(a.shape(), a.shape() + a.ndim());
  throw py::value_error(std::string(fn) + ": argument '" + arg + "' must have shape " +
                        core_str(core) + ", got shape " + shape_str(got));
}

py::array new_array(int type_num, const Shape& shape) {
  PyObject* r = api().PyArray_NewFromDescr_(
      api().PyArray_Type_, api().PyArray_DescrFromType_(type_num), static_cast<int>(shape.size()),
      const_cast<Py_intptr_t*>(reinterpret_cast<const Py_intptr_t*>(shape.data())), nullptr,
      nullptr, 0, nullptr);
  if (!r) throw py::error_already_set();
  return py::reinterpret_steal<py::array>(r);
}

eigrot::batch::Streaming fresh_output_streaming(void* p, std::size_t bytes) noexcept {
  using eigrot::batch::Streaming;
  // (smaller outputs are never streamed: BlockWriter's own size test)
  if (bytes < eigrot::batch::detail::BlockWriter<double>::kStreamBytes) return Streaming::automatic;
#if defined(__linux__)
#ifndef MADV_POPULATE_WRITE
#define MADV_POPULATE_WRITE 23  // Linux 5.14; older kernels say EINVAL
#endif
  static const auto page = static_cast<std::uintptr_t>(sysconf(_SC_PAGESIZE));
  const auto at = reinterpret_cast<std::uintptr_t>(p);
  const std::uintptr_t start = at - at % page;
  if (madvise(reinterpret_cast<void*>(start), bytes + (at - start), MADV_POPULATE_WRITE) == 0)
    return Streaming::automatic;
#else
  static_cast<void>(p);
#endif
  return Streaming::off;
}

void check_out(const char* fn, const py::array& out, const Shape& shape, int type_num) {
  const auto* p = py::detail::array_proxy(out.ptr());
  const auto* d = py::detail::array_descriptor_proxy(p->descr);
  constexpr int need = py::detail::npy_api::NPY_ARRAY_C_CONTIGUOUS_ |
                       py::detail::npy_api::NPY_ARRAY_ALIGNED_ |
                       py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  bool ok = static_cast<std::size_t>(p->nd) == shape.size() && d->type_num == type_num &&
            d->byteorder != '>' && (p->flags & need) == need;
  for (std::size_t k = 0; ok && k < shape.size(); ++k) ok = p->dimensions[k] == shape[k];
  if (ok) return;
  // Something is wrong: the general version finds what and says so.
  check_out(fn, out, shape_t(shape),
            py::reinterpret_steal<py::dtype>(api().PyArray_DescrFromType_(type_num)));
}

void check_out(const char* fn, const py::array& out, const shape_t& shape, const py::dtype& dt) {
  const shape_t got(out.shape(), out.shape() + out.ndim());
  if (got != shape)
    throw py::value_error(std::string(fn) + ": out= must have shape " + shape_str(shape) +
                          ", got shape " + shape_str(got));
  if (out.dtype().num() != dt.num())
    throw py::value_error(std::string(fn) + ": out= must have dtype " + std::string(py::str(dt)) +
                          ", got dtype " + std::string(py::str(out.dtype())));
  if (out.dtype().byteorder() == '>')
    throw py::value_error(std::string(fn) + ": out= must be in native byte order");
  const int fl = py::detail::array_proxy(out.ptr())->flags;
  if (!(fl & py::detail::npy_api::NPY_ARRAY_WRITEABLE_))
    throw py::value_error(std::string(fn) + ": out= must be writeable, got a read-only array");
  if (!(fl & py::detail::npy_api::NPY_ARRAY_C_CONTIGUOUS_) ||
      !(fl & py::detail::npy_api::NPY_ARRAY_ALIGNED_))
    throw py::value_error(std::string(fn) +
                          ": out= must be C-contiguous and aligned, got a strided array");
}

bool overlaps(const py::array& a, const py::array& b) {
  if (a.nbytes() == 0 || b.nbytes() == 0) return false;
  const auto* a0 = static_cast<const char*>(a.data());
  const auto* b0 = static_cast<const char*>(b.data());
  // Both are C-contiguous here, so [data, data + nbytes) is their extent.
  return a0 < b0 + b.nbytes() && b0 < a0 + a.nbytes();
}

// Registration functions, one per topic, each defined in its bind_<topic>.cpp.
// Declared here, where they are called, and not in batching.hpp: adding one
// recompiles this file only, not every topic file.
void bind_quaternion(py::module_& m);
void bind_axis_angle(py::module_& m);
void bind_matrix(py::module_& m);
void bind_euler(py::module_& m);
void bind_statistics(py::module_& m);
void bind_photogrammetry(py::module_& m);
void bind_camera(py::module_& m);
void bind_algebra(py::module_& m);
void bind_rodrigues(py::module_& m);
void bind_davenport(py::module_& m);  // Davenport angles, unwrap_euler
void bind_derivatives(py::module_& m);

}  // namespace eigrot_py

PYBIND11_MODULE(_core, m, pybind11::mod_gil_not_used()) {
  m.doc() = "eigrot._core: batched rotation kernels (private; use the eigrot package)";
  m.attr("__version__") = EIGROT_VERSION_STRING;
  eigrot_py::bind_quaternion(m);
  eigrot_py::bind_axis_angle(m);
  eigrot_py::bind_matrix(m);
  eigrot_py::bind_euler(m);
  // Raised for dask arrays (see to_array); a TypeError for callers that do not catch it.
  pybind11::register_exception<eigrot_py::LazyArrayInput>(m, "LazyArrayInput", PyExc_TypeError);
  // --- statistics (algebra2)
  eigrot_py::bind_statistics(m);
  // photogrammetry
  eigrot_py::bind_photogrammetry(m);
  eigrot_py::bind_camera(m);
  // algebra (issue 15, algebra1)
  eigrot_py::bind_algebra(m);
  eigrot_py::bind_rodrigues(m);
  eigrot_py::bind_davenport(m);
  eigrot_py::bind_derivatives(m);  // derivatives (issue #16)

  // SIMD level of the kernels (simd.hpp): the best the CPU has, unless
  // EIGROT_SIMD=generic. Private: for the tests and the benchmark.
  namespace simd = eigrot_py::simd;
  const char* env = std::getenv("EIGROT_SIMD");
  simd::level = (env && std::string(env) == "generic") ? simd::generic : simd::best();
  m.def("_simd", [] { return simd::level == simd::avx2 ? "avx2" : "generic"; },
        "The instruction set the batch kernels run with: 'avx2' or 'generic' (SSE2).");
  m.def(
      "_set_simd",
      [](const std::string& name) {
        if (name == "generic") {
          simd::level = simd::generic;
        } else if (name == "avx2") {
          if (simd::best() != simd::avx2)
            throw pybind11::value_error("_set_simd: this CPU (or build) has no AVX2 path");
          simd::level = simd::avx2;
        } else {
          throw pybind11::value_error("_set_simd: argument 'name' must be 'generic' or 'avx2', got " +
                                      std::string(pybind11::repr(pybind11::str(name))));
        }
      },
      pybind11::arg("name"), "Select the kernels' instruction set (tests and benchmarks only).");
}
