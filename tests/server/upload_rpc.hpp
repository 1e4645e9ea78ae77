// The upload RPCs as the service tests call them, each with an optional bearer token.
#pragma once
#include <string>
#include <vector>

#include "service_util.hpp"

namespace gsph::server::svctest {

struct Sent {
  grpc::Status status;
  v1::InputFile file;
};

// Streams bytes as an upload announcing `announced` bytes (default: their size), in chunks of
// `chunk`; with cancelAfter > 0 the client cancels after that many data chunks.
inline Sent upload(v1::Gsph::Stub& stub, const std::string& name, const std::string& bytes, std::int64_t announced = -1,
            std::size_t chunk = 100, int cancelAfter = 0, const std::string& token = "") {
  grpc::ClientContext ctx;
  if (!token.empty()) ctx.AddMetadata("authorization", "Bearer " + token);
  Sent s;
  auto w = stub.UploadInput(&ctx, &s.file);
  v1::UploadInputChunk first;
  first.mutable_metadata()->set_display_name(name);
  first.mutable_metadata()->set_total_size(announced < 0 ? bytes.size() : static_cast<std::uint64_t>(announced));
  bool open = w->Write(first);
  int sent = 0;
  for (std::size_t at = 0; open && at < bytes.size(); at += chunk) {
    v1::UploadInputChunk c;
    c.set_data(bytes.substr(at, chunk));
    open = w->Write(c);
    if (cancelAfter > 0 && ++sent == cancelAfter) {
      ctx.TryCancel();
      break;
    }
  }
  if (open && cancelAfter == 0) w->WritesDone();
  s.status = w->Finish();
  return s;
}

inline v1::ListInputsResponse listInputsOf(v1::Gsph::Stub& stub, const std::string& token) {
  grpc::ClientContext ctx;
  if (!token.empty()) ctx.AddMetadata("authorization", "Bearer " + token);
  v1::ListInputsResponse r;
  EXPECT_TRUE(stub.ListInputs(&ctx, {}, &r).ok());
  return r;
}

inline std::vector<v1::InputFile> listInputs(v1::Gsph::Stub& stub, const std::string& token = "") {
  const v1::ListInputsResponse r = listInputsOf(stub, token);
  return {r.inputs().begin(), r.inputs().end()};
}

inline grpc::Status deleteInput(v1::Gsph::Stub& stub, const std::string& id, const std::string& token = "") {
  grpc::ClientContext ctx;
  if (!token.empty()) ctx.AddMetadata("authorization", "Bearer " + token);
  v1::DeleteInputRequest req;
  req.set_input_id(id);
  v1::InputFile out;
  return stub.DeleteInput(&ctx, req, &out);
}

}  // namespace gsph::server::svctest
