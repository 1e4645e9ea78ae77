// Uploaded initial_conditions files (docs/service.md, UploadInput): stored by content as
// DATA/inputs/sha256-<hex>.h5 with a sidecar sha256-<hex>.meta, named in specs by the id
// "sha256:<hex>". An upload is written to DATA/inputs/.partial, hashed (SHA-256, OpenSSL
// libcrypto) and validated with the initial_conditions scene's checks before it is stored;
// a failed or abandoned upload leaves nothing behind. gRPC-free, like the job manager.
#pragma once
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

namespace gsph::server {

struct StoredInput {
  std::string id;           // sha256:<hex>
  std::string displayName;  // last path component of the first upload's name
  std::uint64_t size = 0;
  std::uint64_t particles = 0;
  int dimension = 0;
  double created = 0;               // unix seconds
  std::vector<std::string> owners;  // the token names that uploaded it (a sidecar without any: "default")
};

// Who stores: the name of the caller's token and the bytes its inputs may take (0: no limit).
// A file uploaded by several owners is stored once and counts against each of their quotas.
struct InputOwner {
  std::string name;
  std::uint64_t quotaBytes = 0;
};

// "sha256:" followed by 64 lower-case hex digits.
bool isInputId(std::string_view id);
// The stored file of an id (no check that it exists); InvalidArgument(field) if malformed.
std::filesystem::path inputPath(const std::filesystem::path& dataDir, const std::string& id, const char* field);

class InputStore {
 public:
  // Creates DATA/inputs and empties DATA/inputs/.partial (uploads cut off by a stop).
  InputStore(std::filesystem::path dataDir, std::uint64_t maxBytes);

  // One upload in progress; its temporary file is removed unless finish() stored it.
  class Upload {
   public:
    ~Upload();
    Upload(const Upload&) = delete;
    Upload& operator=(const Upload&) = delete;
    // InvalidArgument when the bytes exceed the announced size.
    void append(const char* data, std::size_t n);
    // Checks the size, validates the file (InvalidArgument naming the dataset or attribute) and
    // stores it, or finds the same content already stored and adds the owner to it;
    // ResourceExhausted("quota") when new content would take the owner past its quota.
    StoredInput finish();

   private:
    friend class InputStore;
    struct Hash;
    Upload(InputStore& store, InputOwner owner, std::string displayName, std::uint64_t totalSize);
    InputStore& store_;
    InputOwner owner_;
    std::string name_;
    std::uint64_t total_, received_ = 0;
    std::filesystem::path temp_;
    std::ofstream out_;
    std::unique_ptr<Hash> hash_;
  };
  // RESOURCE_EXHAUSTED (ResourceExhausted) above the size limit or where the file alone exceeds
  // what is left of the owner's quota, InvalidArgument for size 0.
  std::unique_ptr<Upload> begin(const InputOwner& owner, const std::string& displayName, std::uint64_t totalSize);

  std::vector<StoredInput> list(const std::string& owner) const;  // the owner's inputs, oldest first
  std::uint64_t usedBytes(const std::string& owner) const;        // the bytes of the owner's inputs
  StoredInput get(const std::string& id) const;  // any owner's; NotFound
  // Takes the owner off an input (NotFound if the owner does not hold it). When nobody holds it
  // any more its files are removed through whenUnused(removal): the caller runs the removal once
  // no job uses the file, or throws to keep it. `removedFiles` says whether they went.
  using WhenUnused = std::function<void(const std::function<void()>& removal)>;
  StoredInput remove(const std::string& owner, const std::string& id, const WhenUnused& whenUnused, bool& removedFiles);
  std::uint64_t maxBytes() const { return maxBytes_; }
  const std::filesystem::path& dataDir() const { return dataDir_; }

 private:
  StoredInput readMeta(const std::string& hex) const;  // needs mu_
  void writeMeta(const StoredInput& s, const std::filesystem::path& to) const;
  std::vector<StoredInput> listAll() const;             // needs mu_
  std::uint64_t usedBytesLocked(const std::string& owner) const;
  std::filesystem::path dataDir_, dir_, partial_;
  std::uint64_t maxBytes_;
  mutable std::mutex mu_;  // commits, lists and removals
};

}  // namespace gsph::server
