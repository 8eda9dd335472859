// eigrot/version.hpp - the version of eigrot, set here and only here: CMakeLists.txt
// and pyproject.toml (scikit-build-core's regex provider) read EIGROT_VERSION_STRING.
#pragma once

#define EIGROT_VERSION_MAJOR 0
#define EIGROT_VERSION_MINOR 1
#define EIGROT_VERSION_PATCH 0
#define EIGROT_VERSION_STRING "0.1.0"
