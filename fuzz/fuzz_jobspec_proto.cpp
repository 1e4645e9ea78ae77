// libFuzzer: SubmitJobRequest as binary protobuf (what arrives over gRPC) through the
// submission path (fuzz_common.hpp).
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 64 * 1024) return -1;
  gsph::v1::SubmitJobRequest req;
  if (!req.ParseFromArray(data, static_cast<int>(size))) return 0;  // gRPC answers INTERNAL
  (void)gsph::fuzz::submitPath(req.spec());
  return 0;
}
