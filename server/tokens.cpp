// Tokens file parsing (see tokens.hpp).
#include "tokens.hpp"

#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

namespace gsph::server {

namespace {
bool isGrantName(const std::string& s) {
  return !s.empty() && s.size() <= 64 && std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '.' || c == '-';
  });
}
}  // namespace

std::vector<TokenGrant> readTokensFile(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::invalid_argument("--tokens-file: cannot read " + file.string());
  std::vector<TokenGrant> grants;
  std::set<std::string> names, secrets;
  int lineNo = 0;
  for (std::string line; std::getline(in, line);) {
    ++lineNo;
    if (const auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    std::istringstream words(line);
    std::vector<std::string> w;
    for (std::string x; words >> x;) w.push_back(x);
    if (w.empty()) continue;
    const std::string where = "--tokens-file " + file.string() + " line " + std::to_string(lineNo) + ": ";
    if (w.size() > 3) throw std::invalid_argument(where + "expected NAME SECRET [QUOTA_BYTES], got " + std::to_string(w.size()) + " fields");
    if (w.size() < 2) throw std::invalid_argument(where + "SECRET missing (expected NAME SECRET [QUOTA_BYTES])");
    TokenGrant g{w[0], w[1], 0};
    if (!isGrantName(g.name)) throw std::invalid_argument(where + "NAME must be 1 to 64 characters of A-Z a-z 0-9 _ . -");
    if (g.secret.size() < 16) throw std::invalid_argument(where + "SECRET must have at least 16 characters");
    if (w.size() == 3) {
      const std::string& q = w[2];
      if (q.empty() || !std::all_of(q.begin(), q.end(), [](char c) { return c >= '0' && c <= '9'; }) || q.size() > 19)
        throw std::invalid_argument(where + "QUOTA_BYTES must be a whole number of bytes below 10^19 (0 or absent: the server's --input-quota-bytes)");
      g.quotaBytes = std::stoull(q);
    }
    if (!names.insert(g.name).second) throw std::invalid_argument(where + "NAME '" + g.name + "' appears twice");
    if (!secrets.insert(g.secret).second) throw std::invalid_argument(where + "SECRET of '" + g.name + "' is used by another name");
    grants.push_back(std::move(g));
  }
  if (grants.empty()) throw std::invalid_argument("--tokens-file " + file.string() + ": no token in the file");
  return grants;
}

}  // namespace gsph::server
