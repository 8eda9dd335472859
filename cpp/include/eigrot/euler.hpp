// eigrot/euler.hpp - Euler angles in all 12 sequences and omega-phi-kappa.
// (Issue #3: not yet implemented.)
#pragma once

#include "matrix.hpp"
#include "quaternion.hpp"
