#pragma once
// Writes text to a fresh file under the system temp folder and returns its path.
#include <string>

namespace aca::test {

std::string write_temp_file(const std::string& name, const std::string& text);

}  // namespace aca::test
