// libFuzzer: JobSpec as JSON (protobuf JSON mapping, as `gsph submit` and `gsphd run` send and
// the job store keeps it) through the submission path (fuzz_common.hpp).
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 64 * 1024) return -1;
  const std::string json(reinterpret_cast<const char*>(data), size);
  gsph::v1::JobSpec spec;
  try {
    spec = gsph::server::specFromJson(json);
  } catch (const gsph::InvalidArgument& e) {
    if (e.field() != "spec") gsph::fuzz::finding("malformed JSON reported under another field");
    return 0;
  }
  (void)gsph::fuzz::submitPath(spec);
  return 0;
}
