#pragma once
// The program's version: CMake's project(VERSION), plus the git commit the build was configured at when
// the source was a git checkout (app/CMakeLists.txt generates version.cpp).
#include <string_view>

namespace vitrine::app {

std::string_view versionString(); // "0.1.0" or "0.1.0 (git 0e9db2f)"

} // namespace vitrine::app
