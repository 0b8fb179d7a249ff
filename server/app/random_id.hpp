#pragma once
// Ids no two replicas will both make, and that are never a path: 16 random hex digits (run
// recordings, import jobs, upload files).
#include <string>
#include <string_view>

namespace drift::app {

std::string random_hex_id();            // 16 lowercase hex digits
bool is_hex_id(std::string_view text);  // exactly that shape

}  // namespace drift::app
