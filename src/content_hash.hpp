#pragma once
/// Content hashes that identify a grasp database's inputs (SHA-256 through OpenSSL).
#include <filesystem>
#include <string>

namespace primgrasp::cli {

/// The lowercase hex SHA-256 of `bytes`.
std::string sha256_hex(const std::string& bytes);

/// The SHA-256 of the file's bytes. Throws InputError "<file>: cannot read" when it cannot be
/// read.
std::string file_sha256(const std::filesystem::path& file);

}  // namespace primgrasp::cli
