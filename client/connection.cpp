// gRPC side of the client (the only client file that includes gRPC headers).
#include "connection.hpp"

#include <grpcpp/grpcpp.h>

#include <chrono>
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
v1::AnalyzeStabilityResponse Connection::analyzeStability(const v1::AnalyzeStabilityRequest& req) {
  return impl_->unary<v1::AnalyzeStabilityRequest, v1::AnalyzeStabilityResponse>(&v1::Gsph::Stub::AnalyzeStability, req);
}
v1::ListScenesResponse Connection::scenes() {
  return impl_->unary<v1::ListScenesRequest, v1::ListScenesResponse>(&v1::Gsph::Stub::ListScenes, {});
}
v1::ListSchemesResponse Connection::schemes() {
  return impl_->unary<v1::ListSchemesRequest, v1::ListSchemesResponse>(&v1::Gsph::Stub::ListSchemes, {});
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
