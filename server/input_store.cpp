// The store of uploaded input files (see input_store.hpp).
#include "input_store.hpp"

#include <openssl/evp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <sstream>

#include "gsph/errors.hpp"
#include "gsph/scenes/scenes.hpp"
#include "job.hpp"

namespace gsph::server {

namespace fs = std::filesystem;

namespace {

constexpr std::string_view kIdPrefix = "sha256:";

bool isHex64(std::string_view s) {
  return s.size() == 64 &&
         std::all_of(s.begin(), s.end(), [](char c) { return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'); });
}

std::string fileStem(std::string_view hex) { return "sha256-" + std::string(hex); }

// Only the last path component, without control characters, at most 255 bytes: the name is shown,
// never used as a path.
std::string cleanDisplayName(const std::string& given) {
  std::string name = fs::path(given).filename().string();
  if (name == "." || name == "..") name.clear();
  name.erase(std::remove_if(name.begin(), name.end(), [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; }),
             name.end());
  if (name.size() > 255) name.resize(255);
  return name.empty() ? "upload.h5" : name;
}

double unixNow() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::string randomHex() {
  std::random_device rd;
  std::ostringstream s;
  for (int i = 0; i < 4; ++i) {
    char buf[9];
    std::snprintf(buf, sizeof buf, "%08x", static_cast<unsigned>(rd()));
    s << buf;
  }
  return s.str();
}

void replaceAll(std::string& s, const std::string& from, const std::string& to) {
  if (from.empty()) return;
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size())) s.replace(at, from.size(), to);
}

}  // namespace

bool isInputId(std::string_view id) { return id.substr(0, kIdPrefix.size()) == kIdPrefix && isHex64(id.substr(kIdPrefix.size())); }

fs::path inputPath(const fs::path& dataDir, const std::string& id, const char* field) {
  if (!isInputId(id))
    throw InvalidArgument(field, "'" + id + "' is not an input id (sha256: and 64 lower-case hex digits)");
  return dataDir / "inputs" / (fileStem(std::string_view(id).substr(kIdPrefix.size())) + ".h5");
}

// Incremental SHA-256 (OpenSSL EVP).
struct InputStore::Upload::Hash {
  std::unique_ptr<EVP_MD_CTX, void (*)(EVP_MD_CTX*)> ctx{EVP_MD_CTX_new(), EVP_MD_CTX_free};
  Hash() {
    if (!ctx || EVP_DigestInit_ex(ctx.get(), EVP_sha256(), nullptr) != 1) throw std::runtime_error("SHA-256 unavailable");
  }
  void add(const char* d, std::size_t n) {
    if (EVP_DigestUpdate(ctx.get(), d, n) != 1) throw std::runtime_error("SHA-256 update failed");
  }
  std::string hex() {
    unsigned char md[EVP_MAX_MD_SIZE];
    unsigned int len = 0;
    if (EVP_DigestFinal_ex(ctx.get(), md, &len) != 1) throw std::runtime_error("SHA-256 final failed");
    std::string s;
    char buf[3];
    for (unsigned i = 0; i < len; ++i) {
      std::snprintf(buf, sizeof buf, "%02x", md[i]);
      s += buf;
    }
    return s;
  }
};

InputStore::InputStore(fs::path dataDir, std::uint64_t maxBytes)
    : dataDir_(std::move(dataDir)), dir_(dataDir_ / "inputs"), partial_(dir_ / ".partial"), maxBytes_(maxBytes) {
  fs::create_directories(partial_);
  for (const auto& e : fs::directory_iterator(partial_)) {
    std::error_code ec;
    fs::remove_all(e.path(), ec);
  }
}

std::unique_ptr<InputStore::Upload> InputStore::begin(const InputOwner& owner, const std::string& displayName,
                                                     std::uint64_t totalSize) {
  if (totalSize == 0) throw InvalidArgument("metadata.total_size", "must be > 0 (the size of the file in bytes)");
  if (totalSize > maxBytes_)
    throw ResourceExhausted("metadata.total_size", "the file has " + std::to_string(totalSize) +
                                                       " bytes; this server accepts at most " + std::to_string(maxBytes_) +
                                                       " (--max-input-bytes)");
  if (owner.quotaBytes > 0 && totalSize > owner.quotaBytes)
    throw ResourceExhausted("quota", "the file has " + std::to_string(totalSize) + " bytes; the quota of '" + owner.name +
                                         "' is " + std::to_string(owner.quotaBytes) + " bytes of stored inputs");
  return std::unique_ptr<Upload>(new Upload(*this, owner, cleanDisplayName(displayName), totalSize));
}

InputStore::Upload::Upload(InputStore& store, InputOwner owner, std::string displayName, std::uint64_t totalSize)
    : store_(store), owner_(std::move(owner)), name_(std::move(displayName)), total_(totalSize), hash_(std::make_unique<Hash>()) {
  temp_ = store_.partial_ / (randomHex() + ".part");
  out_.open(temp_, std::ios::binary | std::ios::trunc);
  if (!out_) throw Unavailable("data directory: cannot create a file in " + store_.partial_.string());
}

InputStore::Upload::~Upload() {
  if (out_.is_open()) out_.close();
  std::error_code ec;
  fs::remove(temp_, ec);  // a stored upload was renamed away already
}

void InputStore::Upload::append(const char* data, std::size_t n) {
  if (n > total_ - received_)
    throw InvalidArgument("data", "more bytes than the announced metadata.total_size " + std::to_string(total_));
  out_.write(data, static_cast<std::streamsize>(n));
  if (!out_) throw Unavailable("data directory: cannot write the upload (disk full?)");
  hash_->add(data, n);
  received_ += n;
}

StoredInput InputStore::Upload::finish() {
  if (received_ != total_)
    throw InvalidArgument("data", "the upload ended after " + std::to_string(received_) + " of the announced " +
                                      std::to_string(total_) + " bytes (truncated)");
  out_.close();
  if (out_.fail()) throw Unavailable("data directory: cannot write the upload (disk full?)");
  const std::string hex = hash_->hex();
  InitialConditionsSummary summary;
  try {
    summary = inspectInitialConditions(temp_.string());
  } catch (const InvalidArgument& e) {
    // The scene names the file by its path: here that is the temporary one, so name the upload.
    std::string why = std::string(e.what()).substr(e.field().size() + 2);
    replaceAll(why, temp_.string(), name_);
    throw InvalidArgument(e.field(), why);
  }
  StoredInput s{"sha256:" + hex, name_, total_, summary.particles, summary.dimension, unixNow(), {owner_.name}};
  std::lock_guard lock(store_.mu_);
  const fs::path final = store_.dir_ / (fileStem(hex) + ".h5");
  const fs::path meta = store_.dir_ / (fileStem(hex) + ".meta"), metaTemp = temp_.string() + ".meta";
  const bool stored = fs::exists(final);
  if (stored) {  // the same content, stored before: by this owner, or by others (then it joins them)
    StoredInput before = store_.readMeta(hex);
    if (std::find(before.owners.begin(), before.owners.end(), owner_.name) != before.owners.end()) return before;
    s = before;
    s.owners.push_back(owner_.name);
  }
  const std::uint64_t used = store_.usedBytesLocked(owner_.name);
  if (owner_.quotaBytes > 0 && used + s.size > owner_.quotaBytes)
    throw ResourceExhausted("quota", "'" + owner_.name + "' stores " + std::to_string(used) + " bytes of inputs; this file's " +
                                         std::to_string(s.size) + " would pass its quota of " +
                                         std::to_string(owner_.quotaBytes) + " (gsph inputs; gsph delete-input ID)");
  store_.writeMeta(s, metaTemp);
  fs::rename(metaTemp, meta);
  if (!stored) fs::rename(temp_, final);  // the file appears complete or not at all
  return s;
}

// The sidecar: key=value lines, one owner= line per owner.
void InputStore::writeMeta(const StoredInput& s, const fs::path& to) const {
  std::ofstream m(to, std::ios::trunc);
  char created[64];
  std::snprintf(created, sizeof created, "%.6f", s.created);
  m << "display_name=" << s.displayName << "\nparticles=" << s.particles << "\ndimension=" << s.dimension
    << "\ncreated=" << created << "\n";
  for (const std::string& o : s.owners) m << "owner=" << o << "\n";
  if (!m.flush()) {
    std::error_code ec;
    fs::remove(to, ec);
    throw Unavailable("data directory: cannot write the metadata of an input");
  }
}

StoredInput InputStore::readMeta(const std::string& hex) const {
  const fs::path file = dir_ / (fileStem(hex) + ".h5");
  StoredInput s;
  s.id = "sha256:" + hex;
  std::error_code ec;
  s.size = fs::file_size(file, ec);
  std::ifstream in(dir_ / (fileStem(hex) + ".meta"));
  for (std::string line; std::getline(in, line);) {
    const auto eq = line.find('=');
    if (eq == std::string::npos) continue;
    const std::string key = line.substr(0, eq), value = line.substr(eq + 1);
    try {
      if (key == "display_name") s.displayName = value;
      else if (key == "particles") s.particles = std::stoull(value);
      else if (key == "dimension") s.dimension = std::stoi(value);
      else if (key == "created") s.created = std::stod(value);
      else if (key == "owner") s.owners.push_back(value);
    } catch (const std::exception&) {
      // a damaged sidecar leaves the field at 0
    }
  }
  if (s.owners.empty()) s.owners.push_back("default");  // stored before inputs had owners
  return s;
}

std::vector<StoredInput> InputStore::listAll() const {
  std::vector<StoredInput> out;
  for (const auto& e : fs::directory_iterator(dir_)) {
    const std::string name = e.path().filename().string();
    if (name.size() != 7 + 64 + 3 || name.rfind("sha256-", 0) != 0 || e.path().extension() != ".h5") continue;
    const std::string hex = name.substr(7, 64);
    if (isHex64(hex)) out.push_back(readMeta(hex));
  }
  std::sort(out.begin(), out.end(), [](const StoredInput& a, const StoredInput& b) {
    return a.created != b.created ? a.created < b.created : a.id < b.id;
  });
  return out;
}

namespace {
bool holds(const StoredInput& s, const std::string& owner) {
  return std::find(s.owners.begin(), s.owners.end(), owner) != s.owners.end();
}
}  // namespace

std::vector<StoredInput> InputStore::list(const std::string& owner) const {
  std::lock_guard lock(mu_);
  std::vector<StoredInput> out = listAll();
  std::erase_if(out, [&](const StoredInput& s) { return !holds(s, owner); });
  return out;
}

std::uint64_t InputStore::usedBytesLocked(const std::string& owner) const {
  std::uint64_t used = 0;
  for (const StoredInput& s : listAll())
    if (holds(s, owner)) used += s.size;
  return used;
}

std::uint64_t InputStore::usedBytes(const std::string& owner) const {
  std::lock_guard lock(mu_);
  return usedBytesLocked(owner);
}

StoredInput InputStore::get(const std::string& id) const {
  const fs::path file = inputPath(dataDir_, id, "input_id");
  std::lock_guard lock(mu_);
  if (!fs::exists(file)) throw NotFound("input_id: no uploaded input '" + id + "'");
  return readMeta(id.substr(kIdPrefix.size()));
}

StoredInput InputStore::remove(const std::string& owner, const std::string& id, const WhenUnused& whenUnused,
                               bool& removedFiles) {
  removedFiles = false;
  const fs::path file = inputPath(dataDir_, id, "input_id");
  std::lock_guard lock(mu_);
  const std::string hex = id.substr(kIdPrefix.size());
  if (!fs::exists(file)) throw NotFound("input_id: no uploaded input '" + id + "'");
  StoredInput s = readMeta(hex);
  if (!holds(s, owner)) throw NotFound("input_id: no uploaded input '" + id + "' of '" + owner + "'");
  const fs::path meta = dir_ / (fileStem(hex) + ".meta");
  std::erase(s.owners, owner);
  if (!s.owners.empty()) {  // others still hold it: only the owner goes
    const fs::path temp = partial_ / (randomHex() + ".meta");
    writeMeta(s, temp);
    fs::rename(temp, meta);
    return s;
  }
  whenUnused([&] {
    fs::remove(file);
    std::error_code ec;
    fs::remove(meta, ec);
    removedFiles = true;
  });
  return s;
}

}  // namespace gsph::server
