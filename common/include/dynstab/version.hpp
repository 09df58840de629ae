#pragma once
#include <string_view>
namespace dynstab {
/// Program version, recorded in every stage manifest.
std::string_view version();
}  // namespace dynstab
