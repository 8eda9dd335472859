// eigrot/version.hpp
#pragma once

#define EIGROT_VERSION_MAJOR 0
#define EIGROT_VERSION_MINOR 1
#define EIGROT_VERSION_PATCH 0
#define EIGROT_VERSION_STRING "0.1.0"
