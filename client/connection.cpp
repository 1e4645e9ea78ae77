// gRPC side of the client (the only client file that includes gRPC headers).
#include "connection.hpp"

#include <grpcpp/grpcpp.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "grpc/health/v1/health.grpc.pb.h"
#include "gsph/v1/gsph.grpc.pb.h"

namespace gsph::client {

struct Connection::Impl {
  ConnectionOptions opts;
  std::shared_ptr<grpc::Channel> channel;
  std::unique_ptr<v1::Gsph::Stub> stub;
  std::unique_ptr<grpc::health::v1::Health::Stub> health;

  void prepare(grpc::ClientContext& ctx, bool unary) const {
    if (!opts.token.empty()) ctx.AddMetadata("authorization", "Bearer " + opts.token);
    if (unary)
      ctx.set_deadline(std::chrono::system_clock::now() +
                       std::chrono::milliseconds(static_cast<long>(opts.timeoutS * 1000)));
  }
  static void check(const grpc::Status& st) {
    if (!st.ok()) throw RpcError(st.error_code(), st.error_message());
  }
  template <class Req, class Resp, class M>
  Resp unary(M method, const Req& req) {
    grpc::ClientContext ctx;
    prepare(ctx, true);
    Resp resp;
    check(((*stub).*method)(&ctx, req, &resp));
    return resp;
  }
};

Connection::Connection(const ConnectionOptions& options) : impl_(std::make_unique<Impl>()) {
  impl_->opts = options;
  std::shared_ptr<grpc::ChannelCredentials> creds;
  if (!options.caCert.empty()) {
    std::ifstream in(options.caCert);
    if (!in) throw std::runtime_error("cannot read CA certificate " + options.caCert);
    std::stringstream ss;
    ss << in.rdbuf();
    grpc::SslCredentialsOptions ssl;
    ssl.pem_root_certs = ss.str();
    creds = grpc::SslCredentials(ssl);
  } else {
    creds = grpc::InsecureChannelCredentials();
  }
  grpc::ChannelArguments args;
  args.SetMaxReceiveMessageSize(16 << 20);
  impl_->channel = grpc::CreateCustomChannel(options.server, creds, args);
  impl_->stub = v1::Gsph::NewStub(impl_->channel);
  impl_->health = grpc::health::v1::Health::NewStub(impl_->channel);
}

Connection::~Connection() = default;

v1::Job Connection::submit(const v1::SubmitJobRequest& req) {
  return impl_->unary<v1::SubmitJobRequest, v1::Job>(&v1::Gsph::Stub::SubmitJob, req);
}
v1::Job Connection::get(const std::string& id) {
  v1::GetJobRequest req;
  req.set_job_id(id);
  return impl_->unary<v1::GetJobRequest, v1::Job>(&v1::Gsph::Stub::GetJob, req);
}
v1::ListJobsResponse Connection::list(const v1::ListJobsRequest& req) {
  return impl_->unary<v1::ListJobsRequest, v1::ListJobsResponse>(&v1::Gsph::Stub::ListJobs, req);
}
v1::Job Connection::cancel(const std::string& id) {
  v1::CancelJobRequest req;
  req.set_job_id(id);
  return impl_->unary<v1::CancelJobRequest, v1::Job>(&v1::Gsph::Stub::CancelJob, req);
}
v1::Job Connection::resume(const std::string& id) {
  v1::ResumeJobRequest req;
  req.set_job_id(id);
  return impl_->unary<v1::ResumeJobRequest, v1::Job>(&v1::Gsph::Stub::ResumeJob, req);
}
v1::AnalyzeStabilityResponse Connection::analyzeStability(const v1::AnalyzeStabilityRequest& req) {
  return impl_->unary<v1::AnalyzeStabilityRequest, v1::AnalyzeStabilityResponse>(&v1::Gsph::Stub::AnalyzeStability, req);
}
v1::ListScenesResponse Connection::scenes() {
  return impl_->unary<v1::ListScenesRequest, v1::ListScenesResponse>(&v1::Gsph::Stub::ListScenes, {});
}
v1::ListSchemesResponse Connection::schemes() {
  return impl_->unary<v1::ListSchemesRequest, v1::ListSchemesResponse>(&v1::Gsph::Stub::ListSchemes, {});
}

v1::ListInputsResponse Connection::inputs() {
  return impl_->unary<v1::ListInputsRequest, v1::ListInputsResponse>(&v1::Gsph::Stub::ListInputs, {});
}
v1::InputFile Connection::deleteInput(const std::string& inputId) {
  v1::DeleteInputRequest req;
  req.set_input_id(inputId);
  return impl_->unary<v1::DeleteInputRequest, v1::InputFile>(&v1::Gsph::Stub::DeleteInput, req);
}

v1::InputFile Connection::upload(const std::string& path, const std::string& displayName) {
  constexpr std::size_t kChunk = 256 << 10;  // well under the server's default 1 MiB message limit
  std::ifstream in(path, std::ios::binary);
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (!in || ec) throw std::runtime_error("cannot read " + path);
  grpc::ClientContext ctx;
  impl_->prepare(ctx, false);
  v1::InputFile resp;
  auto writer = impl_->stub->UploadInput(&ctx, &resp);
  v1::UploadInputChunk first;
  first.mutable_metadata()->set_display_name(displayName.empty() ? std::filesystem::path(path).filename().string()
                                                                 : displayName);
  first.mutable_metadata()->set_total_size(size);
  bool open = writer->Write(first);
  std::string buf(kChunk, '\0');
  while (open && in) {
    in.read(buf.data(), static_cast<std::streamsize>(kChunk));
    const auto n = static_cast<std::size_t>(in.gcount());
    if (n == 0) break;
    v1::UploadInputChunk c;
    c.set_data(buf.data(), n);
    open = writer->Write(c);  // false: the server answered early (an error), read by Finish
  }
  if (open) writer->WritesDone();
  Impl::check(writer->Finish());
  return resp;
}

void Connection::watch(const v1::WatchJobRequest& req, const std::function<bool(const v1::JobEvent&)>& onEvent) {
  grpc::ClientContext ctx;
  impl_->prepare(ctx, false);
  auto reader = impl_->stub->WatchJob(&ctx, req);
  v1::JobEvent ev;
  while (reader->Read(&ev)) {
    if (!onEvent(ev)) {
      ctx.TryCancel();
      break;
    }
  }
  const grpc::Status st = reader->Finish();
  if (st.error_code() != grpc::StatusCode::CANCELLED) Impl::check(st);
}

void Connection::fetch(const v1::FetchResultRequest& req, const std::function<void(const v1::ResultChunk&)>& onChunk) {
  grpc::ClientContext ctx;
  impl_->prepare(ctx, false);
  auto reader = impl_->stub->FetchResult(&ctx, req);
  v1::ResultChunk c;
  while (reader->Read(&c)) onChunk(c);
  Impl::check(reader->Finish());
}

bool Connection::healthy(const std::string& service, std::string* status) {
  grpc::ClientContext ctx;
  impl_->prepare(ctx, true);
  grpc::health::v1::HealthCheckRequest req;
  req.set_service(service);
  grpc::health::v1::HealthCheckResponse resp;
  Impl::check(impl_->health->Check(&ctx, req, &resp));
  if (status) *status = grpc::health::v1::HealthCheckResponse::ServingStatus_Name(resp.status());
  return resp.status() == grpc::health::v1::HealthCheckResponse::SERVING;
}

}  // namespace gsph::client
