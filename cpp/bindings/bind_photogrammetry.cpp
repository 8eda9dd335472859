// bind_photogrammetry.cpp - yaw-pitch-roll, DJI gimbal angles and
// omega-phi-kappa (eigrot.photogrammetry; private names _core._photo_*). The
// camera matrices and poses: bind_camera.cpp.
//
// Conversions to angles return (angles, n_gimbal, first_gimbal_index), as
// bind_euler.cpp's: the Python wrappers apply the gimbal= policy.
#include <string>
#include <type_traits>

#include "angles.hpp"
#include "batching.hpp"
#include "eigrot/batch/photogrammetry.hpp"

namespace eigrot_py {

namespace {
using eigrot::BatchStatus;
using eigrot::index_t;
namespace kb = eigrot::batch;

constexpr const char* kCamNotRotation =
    "argument 'camera_to_body' is not a rotation matrix (M M^T - I or cof(M) - M exceeds 1e-4, "
    "e.g. a reflection, a scaled matrix or garbage)";

/// kb::ypr_to_opk / kb::opk_to_ypr of gathered arguments (cam nullptr: the nadir mount).
/// Both bindings of a direction (with and without camera_to_body) call it through
/// simd::call with the same argument types: one flattened AVX2 copy per direction and
/// dtype, where a kernel per Batch<2> / Batch<3> lambda made two (each ~75 KB of code,
/// with euler_to_matrix and matrix_to_euler inlined).
template <bool Forward>
struct ChainKernel {
  double atol;
  BatchStatus* gimbal;
  template <class T>
  BatchStatus operator()(T* o, const T* const angles, const index_t angles_step,
                         const T* const conv, const index_t conv_step, const T* const cam,
                         const index_t cam_step, const index_t n) const {
    if constexpr (Forward) {
      return kb::ypr_to_opk(angles, angles_step, conv, conv_step, cam, cam_step, o, n,
                            static_cast<T>(atol), *gimbal);
    } else {
      return kb::opk_to_ypr(angles, angles_step, conv, conv_step, cam, cam_step, o, n,
                            static_cast<T>(atol), *gimbal);
    }
  }
};

/// ypr_to_opk / opk_to_ypr: (angles, convergence[, camera_to_body]).
template <bool Forward>
py::tuple chain(const char* fn, const char* angles_name, py::handle angles, py::handle conv,
                py::handle cam, double atol, py::handle out) {
  BatchStatus g;
  // both lambdas below call this one with the batch's arguments, so that simd::call
  // sees the same argument types from both
  auto gathered = [&g, atol](auto* o, const auto* a, index_t as, const auto* c, index_t cs,
                             const auto* m, index_t ms, index_t n) {
    ChainKernel<Forward> k{atol, &g};
    return simd::call(k, o, a, as, c, cs, m, ms, n);
  };
  if (cam.is_none()) {
    Batch<2> b(fn, {{{angles, angles_name, {3}}, {conv, "convergence", {}}}});
    py::object r = b.run(out, {3}, "",
                         simd::Direct{[&](auto* o, const auto& in, const auto& step, index_t n) {
                           using T = scalar_of<decltype(in[0])>;
                           return gathered(o, in[0], step[0], in[1], step[1],
                                           static_cast<const T*>(nullptr), index_t(0), n);
                         }});
    return with_gimbal(b, std::move(r), g);
  }
  Batch<3> b(fn, {{{angles, angles_name, {3}}, {conv, "convergence", {}},
                   {cam, "camera_to_body", {3, 3}}}});
  py::object r = b.run(out, {3}, kCamNotRotation,
                       simd::Direct{[&](auto* o, const auto& in, const auto& step, index_t n) {
                         return gathered(o, in[0], step[0], in[1], step[1], in[2], step[2], n);
                       }});
  return with_gimbal(b, std::move(r), g);
}

py::tuple ypr_to_opk(py::handle ypr, py::handle conv, py::handle cam, double atol,
                     py::handle out) {
  return chain<true>("ypr_to_opk", "ypr", ypr, conv, cam, atol, out);
}

py::tuple opk_to_ypr(py::handle opk, py::handle conv, py::handle cam, double atol,
                     py::handle out) {
  return chain<false>("opk_to_ypr", "opk", opk, conv, cam, atol, out);
}

py::tuple dji_gimbal_to_ypr(py::handle yaw, py::handle pitch, py::handle roll, double atol,
                            py::handle out) {
  Batch<3> b("dji_gimbal_to_ypr", {{{yaw, "yaw", {}}, {pitch, "pitch", {}}, {roll, "roll", {}}}});
  BatchStatus g;
  py::object r = b.run(out, {3}, "", [&g, atol](auto* o, const auto& in, const auto& step,
                                                index_t n) {
    using T = scalar_of<decltype(in[0])>;
    kb::dji_gimbal_to_ypr(in[0], step[0], in[1], step[1], in[2], step[2], o, n,
                          static_cast<T>(atol), g);
    return BatchStatus{};
  });
  return with_gimbal(b, std::move(r), g);
}

}  // namespace

void bind_photogrammetry(py::module_& m) {
  using py::arg;
  const auto none = py::none();
  const double atol = eigrot::gimbal_atol<double>;
  m.def("_photo_ypr_to_opk", &ypr_to_opk, arg("ypr"), arg("convergence"),
        arg("camera_to_body") = none, arg("atol") = atol, arg("out") = none);
  m.def("_photo_opk_to_ypr", &opk_to_ypr, arg("opk"), arg("convergence"),
        arg("camera_to_body") = none, arg("atol") = atol, arg("out") = none);
  m.def("_photo_dji_gimbal_to_ypr", &dji_gimbal_to_ypr, arg("yaw"), arg("pitch"), arg("roll"),
        arg("atol") = atol, arg("out") = none);
}

}  // namespace eigrot_py
