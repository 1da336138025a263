#pragma once
// SHA-256 (FIPS 180-4) of byte strings and files, as 64 lower-case hex digits (what `sha256sum` prints): the
// provenance of imported specimens records the checksum of every source file.
#include <string>
#include <string_view>

namespace aerobpm {

std::string sha256_hex(std::string_view data);
// Reads the file in blocks; throws std::runtime_error naming the path and the system's reason.
std::string sha256_file(const std::string& path);

}  // namespace aerobpm
