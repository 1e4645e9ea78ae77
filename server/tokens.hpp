// The server's tokens: --token (named "default") and the lines of --tokens-file, each a name, a
// secret and an optional quota of stored input bytes (docs/service.md, "Tokens and quotas").
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace gsph::server {

struct TokenGrant {
  std::string name;             // [A-Za-z0-9_.-], 1 to 64 characters: owner of its uploads
  std::string secret;           // what "authorization: Bearer <secret>" carries
  std::uint64_t quotaBytes = 0;  // stored input bytes; 0: the server's --input-quota-bytes
};

// Reads a tokens file: one grant per line, "NAME SECRET [QUOTA_BYTES]", '#' starts a comment.
// std::invalid_argument naming the file, the line and the field for a malformed line, a
// repeated name or secret, or a secret shorter than 16 characters.
std::vector<TokenGrant> readTokensFile(const std::filesystem::path& file);

}  // namespace gsph::server
