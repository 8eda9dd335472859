// bind_camera.cpp - camera matrices of omega-phi-kappa, axis flips and poses
// (eigrot/camera.hpp; eigrot.photogrammetry, private names _core._photo_*).
// Apart from bind_photogrammetry.cpp so that the two halves of the
// photogrammetry bindings compile in parallel (it was the extension's
// heaviest translation unit).
//
// camera_matrix_to_opk returns (angles, n_gimbal, first_gimbal_index), as
// bind_euler.cpp's conversions to angles: the Python wrapper applies the
// gimbal= policy.
#include <string>

#include "angles.hpp"
#include "batching.hpp"
#include "eigrot/batch/photogrammetry.hpp"

namespace eigrot_py {

namespace {
using eigrot::BatchStatus;
using eigrot::CameraConvention;
using eigrot::index_t;
namespace kb = eigrot::batch;

constexpr const char* kRNotRotation =
    "argument 'R' is not a rotation matrix (R R^T - I or cof(R) - R exceeds 1e-4, e.g. a "
    "reflection, a scaled matrix or garbage; pass check=False to convert it anyway)";

CameraConvention parse_convention(const char* fn, py::handle conv) {
  if (py::isinstance<py::str>(conv)) {
    const std::string s = py::str(conv);
    if (s == "opencv") return CameraConvention::opencv;
    if (s == "patb") return CameraConvention::patb;
  }
  throw py::value_error(std::string(fn) + ": argument 'convention' must be 'opencv' or 'patb', got " +
                        std::string(py::repr(conv)));
}

py::object opk_to_camera_matrix(py::handle opk, py::handle conv_arg, py::handle out) {
  const CameraConvention conv = parse_convention("opk_to_camera_matrix", conv_arg);
  Batch<1> b("opk_to_camera_matrix", {{{opk, "opk", {3}}}});
  return b.run(out, {3, 3}, "", [conv](auto* o, const auto& in, const auto&, index_t n) {
    kb::opk_to_camera_matrix(in[0], o, n, conv);
    return BatchStatus{};
  });
}

py::tuple camera_matrix_to_opk(py::handle R, py::handle conv_arg, py::handle check_arg,
                               double atol, py::handle out) {
  const CameraConvention conv = parse_convention("camera_matrix_to_opk", conv_arg);
  const bool check = flag_arg(check_arg, "camera_matrix_to_opk", "check");
  Batch<1> b("camera_matrix_to_opk", {{{R, "R", {3, 3}}}});
  BatchStatus g;
  py::object r = b.run(out, {3}, kRNotRotation,
                       [&g, conv, check, atol](auto* o, const auto& in, const auto&, index_t n) {
                         using T = scalar_of<decltype(in[0])>;
                         return kb::camera_matrix_to_opk(in[0], o, n, conv, check,
                                                         static_cast<T>(atol), g);
                       });
  return with_gimbal(b, std::move(r), g);
}

py::object flip_camera_axes(py::handle R, py::handle c2w_arg, py::handle out) {
  const bool c2w = flag_arg(c2w_arg, "flip_camera_axes", "camera_to_world");
  Batch<1> b("flip_camera_axes", {{{R, "R", {3, 3}}}});
  return b.run(out, {3, 3}, "", [c2w](auto* o, const auto& in, const auto&, index_t n) {
    kb::flip_camera_axes(in[0], o, n, c2w);
    return BatchStatus{};
  });
}

template <bool Center>
py::object pose(const char* fn, const char* vname, py::handle R, py::handle v,
                py::handle check_arg, py::handle out) {
  const bool check = flag_arg(check_arg, fn, "check");
  Batch<2> b(fn, {{{R, "R", {3, 3}}, {v, vname, {3}}}});
  return b.run(out, {3}, kRNotRotation,
               [check](auto* o, const auto& in, const auto& step, index_t n) {
                 if constexpr (Center) {
                   return kb::camera_center(in[0], step[0], in[1], step[1], o, n, check);
                 } else {
                   return kb::camera_translation(in[0], step[0], in[1], step[1], o, n, check);
                 }
               });
}

py::object camera_center(py::handle R, py::handle t, py::handle check, py::handle out) {
  return pose<true>("camera_center", "t", R, t, check, out);
}

py::object camera_translation(py::handle R, py::handle C, py::handle check, py::handle out) {
  return pose<false>("camera_translation", "C", R, C, check, out);
}

}  // namespace

void bind_camera(py::module_& m) {
  using py::arg;
  const auto none = py::none();
  const double atol = eigrot::gimbal_atol<double>;
  m.def("_photo_opk_to_camera_matrix", &opk_to_camera_matrix, arg("opk"),
        arg("convention") = "opencv", arg("out") = none);
  m.def("_photo_camera_matrix_to_opk", &camera_matrix_to_opk, arg("R"),
        arg("convention") = "opencv", arg("check") = true, arg("atol") = atol, arg("out") = none);
  m.def("_photo_flip_camera_axes", &flip_camera_axes, arg("R"), arg("camera_to_world") = false,
        arg("out") = none);
  m.def("_photo_camera_center", &camera_center, arg("R"), arg("t"), arg("check") = true,
        arg("out") = none);
  m.def("_photo_camera_translation", &camera_translation, arg("R"), arg("C"),
        arg("check") = true, arg("out") = none);
}

}  // namespace eigrot_py
