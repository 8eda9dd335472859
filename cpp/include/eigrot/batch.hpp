// eigrot/batch.hpp - the batch layer: kernels over contiguous arrays, one
// header per concept in eigrot/batch/ (this header includes them all).
//
//   batch/quaternion.hpp  quaternion algebra, rotating vectors, quaternion <-> matrix
//   batch/axis_angle.hpp  axis-angle and rotation vectors
//   batch/matrix.hpp      elementary matrices, rotation test, orthonormalize
//   batch/euler.hpp       Euler angles (12 sequences x intrinsic / extrinsic) and omega-phi-kappa
//   batch/block.hpp       the block machinery they share: SoA loads, AoS stores,
//                         streaming writes (BlockWriter, Streaming), prefetch
//   batch/elements.hpp    per-element checks: rescaling, zero quaternions, the block
//                         rotation test of matrices, the canonical sign of a block
//
// The layer sits on the single-rotation API (eigrot/<concept>.hpp), which
// sits on the numerical building blocks (eigrot/detail/); no single-rotation
// header includes a batch header (checked by tests/cpp/CMakeLists.txt).
//
// Each kernel processes n rotations stored back to back in C order:
// quaternions as 4 scalars [w, x, y, z], matrices as 9 scalars (row-major),
// vectors as 3, angles as 1. An input `step` is the distance in scalars
// between consecutive elements: its element size for a full batch, or 0 to
// broadcast one element over the batch. Outputs are always dense.
//
// Kernels load each element completely before storing its result, so an
// output may be the very same array as an input of the same element size
// (in-place use). They never throw and never allocate; elements whose input
// violates a precondition (zero quaternion, zero axis with a non-zero angle,
// a matrix that is no rotation) get NaN and are counted in the returned
// BatchStatus, with the first index, for the caller to report. Quaternions
// and axes are rescaled by a power of two where their squared norm would
// underflow or overflow (batch/elements.hpp), so any finite non-zero input works.
//
// Speed. Most kernels work on blocks of kBlock elements (batch/block.hpp):
// structure-of-arrays locals, branch-free loops that the compiler
// vectorises, then a scalar fix-up pass for the rare bad elements. The
// vectorised loops do exactly the arithmetic of the single-rotation
// functions in the same order, mostly through shared inline functions
// (quat_to_matrix_entries, shepperd, xyz_entries, ...), with no
// reassociation and no FMA contraction, so results are bit for bit those of
// the single-rotation functions. The trigonometric conversions compute a
// block's sines and cosines in one vectorised pass (eigrot/detail/half_angle.hpp,
// eigrot/detail/sincos.hpp), the extractions their arctangents with
// eigrot/detail/atan2.hpp.
//
// For GCC to vectorise the loops, compile with -O3 -fno-math-errno
// -fno-trapping-math (the Python extension does; neither flag changes a
// result, see the README's C++ section). The extension also runs every kernel
// from a copy compiled for AVX2 when the CPU has it (cpp/bindings/simd.hpp).
// Large outputs are written with streaming stores (BlockWriter; see Streaming).
#pragma once

#include "batch/algebra.hpp"
#include "batch/axis_angle.hpp"
#include "batch/block.hpp"
#include "batch/davenport.hpp"
#include "batch/derivatives.hpp"
#include "batch/elements.hpp"
#include "batch/euler.hpp"
#include "batch/euler_series.hpp"
#include "batch/matrix.hpp"
#include "batch/photogrammetry.hpp"
#include "batch/quaternion.hpp"
#include "batch/rodrigues.hpp"
#include "batch/so3.hpp"
#include "batch/statistics.hpp"
#include "types.hpp"

#define EIGROT_BATCH_LAYER 1
