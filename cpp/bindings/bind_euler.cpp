// bind_euler.cpp - Euler angles (12 sequences) and omega-phi-kappa.
#include "batching.hpp"

namespace eigrot_py {

void bind_euler(py::module_& /*m*/) {
  // Euler and omega-phi-kappa bindings: issue #3 (not yet implemented).
}

}  // namespace eigrot_py
