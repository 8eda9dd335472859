// angles.hpp - what the bindings of angle conversions share (bind_euler.cpp,
// bind_derivatives.cpp, bind_photogrammetry.cpp, bind_camera.cpp): the `seq`
// argument (scipy's sequence string, one rule and one message; 1 to 3 axes for the
// functions from angles), the
// (angles, n_gimbal, first_gimbal_index) result of conversions to angles, and
// the scalar type of a kernel argument.
#pragma once

#include <pybind11/pybind11.h>

#include <cstddef>
#include <string>
#include <type_traits>
#include <utility>

#include "batching.hpp"
#include "eigrot/euler.hpp"  // parse_sequence
#include "eigrot/types.hpp"  // EulerSequence, BatchStatus

namespace eigrot_py {

/// What a valid `seq` is, for the error messages.
inline constexpr const char* kValidSeq =
    "three letters from x, y, z with no two neighbours equal, all lower case (extrinsic: "
    "xyz xzy yxz yzx zxy zyx xyx xzx yxy yzy zxz zyz) or all upper case (intrinsic: "
    "XYZ XZY YXZ YZX ZXY ZYX XYX XZX YXY YZY ZXZ ZYZ)";

/// The Euler sequence named by `seq` (a str; eigrot::parse_sequence's rule), else a
/// ValueError naming the function `fn`, the argument, what is valid and what came.
inline eigrot::EulerSequence parse_seq(const char* fn, py::handle seq) {
  if (py::isinstance<py::str>(seq)) {
    const std::string s = py::str(seq);
    if (const auto q = eigrot::parse_sequence(s)) return *q;
    throw py::value_error(std::string(fn) + ": argument 'seq' must be " + kValidSeq + ", got " +
                          std::string(py::repr(seq)));
  }
  throw py::value_error(std::string(fn) + ": argument 'seq' must be a string of " + kValidSeq +
                        ", got " + std::string(py::repr(seq)));
}

/// Sequences of 1 to 3 axes (scipy's from_euler "z", "XY"; eigrot::EulerAxes) for the
/// functions from angles, and their angles argument read as scipy does (shape (..., k),
/// a scalar for one axis; the shape error names the sequence). Defined in bind_euler.cpp.
eigrot::EulerAxes parse_axes(const char* fn, py::handle seq);
/// `core` is set to the core shape Batch must check: (count,), or () for a
/// Python number given for a 1-axis sequence (held by Batch without an array).
py::object short_angles(const char* fn, py::handle angles, const eigrot::EulerAxes& axes,
                        py::handle seq, Core& core);

/// (angles, count, first index as a string) for conversions to angles: the
/// Python wrappers turn the count of rotations inside the gimbal-lock band into
/// a warning, an error or nothing (gimbal="warn" / "raise" / "ignore").
template <std::size_t K>
py::tuple with_gimbal(const Batch<K>& b, py::object angles, const eigrot::BatchStatus& g) {
  return py::make_tuple(std::move(angles), g.count,
                        g.count ? index_str(g.first, b.batch_shape()) : std::string());
}

/// The scalar type of a kernel argument (const T* -> T) inside Batch::run's lambdas.
template <class T>
using scalar_of = std::remove_const_t<std::remove_pointer_t<std::decay_t<T>>>;

}  // namespace eigrot_py
