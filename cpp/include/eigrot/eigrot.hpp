// eigrot/eigrot.hpp - umbrella header: everything eigrot offers to C++.
//
// Conventions (identical to the Python package):
//  * quaternions [w, x, y, z] (scalar first) in arrays, Eigen::Quaternion<T>
//    in the single-rotation API, Hamilton algebra, r' = q r q^-1;
//  * a rotation matrix M acts on column vectors, M v (active); passive forms
//    are the transposes and are asked for by name (`passive = true`);
//  * angles in radians.
#pragma once

#include "algebra.hpp"
#include "axis_angle.hpp"
#include "batch.hpp"
#include "camera.hpp"
#include "davenport.hpp"
#include "derivatives.hpp"
#include "euler.hpp"
#include "euler_series.hpp"
#include "matrix.hpp"
#include "photogrammetry.hpp"
#include "quaternion.hpp"
#include "rodrigues.hpp"
#include "so3.hpp"
#include "statistics.hpp"
#include "types.hpp"
#include "version.hpp"
