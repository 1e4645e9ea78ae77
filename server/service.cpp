// The gsph.v1.Gsph service (transport only: authorize -> convert -> job manager -> map status)
// and ServerApp, which builds the gRPC server around it.
#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/grpcpp.h>
#include <grpcpp/health_check_service_interface.h>
#include <spdlog/spdlog.h>

#include <fstream>
#include <sstream>

#include "convert.hpp"
#include "gsph/errors.hpp"
#include "gsph/v1/gsph.grpc.pb.h"
#include "server_app.hpp"
#include "status.hpp"

namespace gsph::server {

namespace {

constexpr std::size_t kChunkBytes = 1 << 20;  // FetchResult chunks: at most 1 MiB

class GsphService final : public v1::Gsph::Service {
 public:
  GsphService(JobManager& jobs, std::string token) : jobs_(jobs), token_(std::move(token)) {}

  grpc::Status SubmitJob(grpc::ServerContext* ctx, const v1::SubmitJobRequest* req, v1::Job* out) override {
    return call(ctx, "SubmitJob", [&] {
      const RunSpec spec = toRunSpec(req->spec());
      const JobRecord r = jobs_.submit(spec, specToJson(req->spec()), req->request_id(), req->spec().limits().max_wall_time_s());
      spdlog::info("submitted {} (scene {}, {} particles)", r.id, r.spec.scene, r.particles);
      toProto(r, out);
      out->mutable_result_files()->Clear();
      return grpc::Status::OK;
    });
  }

  grpc::Status GetJob(grpc::ServerContext* ctx, const v1::GetJobRequest* req, v1::Job* out) override {
    return call(ctx, "GetJob", [&] {
      toProto(jobs_.get(req->job_id()), out);
      for (const auto& f : jobs_.resultFiles(req->job_id())) out->add_result_files(f);
      return grpc::Status::OK;
    });
  }

  grpc::Status ListJobs(grpc::ServerContext* ctx, const v1::ListJobsRequest* req, v1::ListJobsResponse* out) override {
    return call(ctx, "ListJobs", [&] {
      std::vector<JobState> states;
      for (int s : req->states()) states.push_back(fromProto(static_cast<v1::JobState>(s)));
      const ListResult r = jobs_.list(req->page_size(), req->page_token(), states);
      for (const JobRecord& j : r.jobs) toProto(j, out->add_jobs());
      out->set_next_page_token(r.nextPageToken);
      return grpc::Status::OK;
    });
  }

  grpc::Status CancelJob(grpc::ServerContext* ctx, const v1::CancelJobRequest* req, v1::Job* out) override {
    return call(ctx, "CancelJob", [&] {
      toProto(jobs_.cancel(req->job_id()), out);
      spdlog::info("cancel requested for {}", req->job_id());
      return grpc::Status::OK;
    });
  }

  grpc::Status WatchJob(grpc::ServerContext* ctx, const v1::WatchJobRequest* req,
                        grpc::ServerWriter<v1::JobEvent>* writer) override {
    return call(ctx, "WatchJob", [&] {
      WatchOptions opts;
      opts.includeFields = req->include_fields();
      opts.fieldStride = req->field_stride();
      opts.fieldInterval = req->field_interval_s();
      auto watch = jobs_.watch(req->job_id(), opts);
      while (!ctx->IsCancelled()) {
        auto batch = watch->next(std::chrono::milliseconds(200));
        if (!batch) return grpc::Status::OK;
        for (const JobEvent& e : *batch) {
          v1::JobEvent ev;
          ev.set_seq(e.seq);
          switch (e.kind) {
            case JobEvent::Kind::State: toProto(e.job, ev.mutable_job()); break;
            case JobEvent::Kind::Progress: toProto(e.progress, ev.mutable_progress()); break;
            case JobEvent::Kind::Fields: toProto(*e.fields, ev.mutable_fields()); break;
          }
          if (!writer->Write(ev)) return grpc::Status(grpc::StatusCode::CANCELLED, "the watcher went away");
        }
      }
      return grpc::Status(grpc::StatusCode::CANCELLED, "the watcher went away");
    });
  }

  grpc::Status FetchResult(grpc::ServerContext* ctx, const v1::FetchResultRequest* req,
                           grpc::ServerWriter<v1::ResultChunk>* writer) override {
    return call(ctx, "FetchResult", [&] {
      const JobRecord job = jobs_.get(req->job_id());
      if (job.state == JobState::Queued)
        throw FailedPrecondition("job_id: job " + job.id + " is queued and has no results yet");
      const std::vector<std::string> all = jobs_.resultFiles(job.id);
      std::vector<std::string> files(req->files().begin(), req->files().end());
      if (files.empty()) files = all;
      for (const std::string& f : files)
        if (std::find(all.begin(), all.end(), f) == all.end())
          throw NotFound("files: job " + job.id + " has no result file '" + f + "'");
      std::vector<char> buf(kChunkBytes);
      for (const std::string& f : files) {
        std::ifstream in(jobs_.resultDir(job.id) / f, std::ios::binary);
        in.seekg(0, std::ios::end);
        const std::uint64_t size = static_cast<std::uint64_t>(in.tellg());
        in.seekg(0);
        std::uint64_t offset = 0;
        do {
          const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(kChunkBytes, size - offset));
          in.read(buf.data(), static_cast<std::streamsize>(n));
          v1::ResultChunk c;
          c.set_file_name(f);
          c.set_offset(offset);
          c.set_file_size(size);
          c.set_data(buf.data(), n);
          offset += n;
          c.set_last(offset >= size);
          if (ctx->IsCancelled() || !writer->Write(c)) return grpc::Status(grpc::StatusCode::CANCELLED, "fetch cancelled");
        } while (offset < size);
      }
      return grpc::Status::OK;
    });
  }

  grpc::Status AnalyzeStability(grpc::ServerContext* ctx, const v1::AnalyzeStabilityRequest* req,
                                v1::AnalyzeStabilityResponse* out) override {
    return call(ctx, "AnalyzeStability", [&] {
      analyzeStability(*req, out);
      return grpc::Status::OK;
    });
  }

  grpc::Status ListScenes(grpc::ServerContext* ctx, const v1::ListScenesRequest*, v1::ListScenesResponse* out) override {
    return call(ctx, "ListScenes", [&] {
      listScenes(out);
      return grpc::Status::OK;
    });
  }

  grpc::Status ListSchemes(grpc::ServerContext* ctx, const v1::ListSchemesRequest*, v1::ListSchemesResponse* out) override {
    return call(ctx, "ListSchemes", [&] {
      listSchemes(out);
      return grpc::Status::OK;
    });
  }

 private:
  // Token check, error mapping and logging shared by every RPC.
  template <class F>
  grpc::Status call(grpc::ServerContext* ctx, const char* name, F&& f) {
    if (!token_.empty()) {
      const auto& md = ctx->client_metadata();
      auto it = md.find("authorization");
      const std::string expected = "Bearer " + token_;
      bool ok = it != md.end() && it->second.size() == expected.size();
      if (ok) {
        unsigned char diff = 0;  // constant-time compare
        for (std::size_t i = 0; i < expected.size(); ++i) diff |= static_cast<unsigned char>(it->second.data()[i] ^ expected[i]);
        ok = diff == 0;
      }
      if (!ok) {
        spdlog::warn("{}: rejected call from {} without a valid token", name, ctx->peer());
        return {grpc::StatusCode::UNAUTHENTICATED, "missing or wrong bearer token (metadata 'authorization')"};
      }
    }
    grpc::Status st = guarded(f);
    if (!st.ok() && st.error_code() != grpc::StatusCode::CANCELLED)
      spdlog::info("{}: {} {}", name, int(st.error_code()), st.error_message());
    return st;
  }

  JobManager& jobs_;
  std::string token_;
};

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

struct ServerApp::Impl {
  explicit Impl(ServerOptions o) : opts(std::move(o)), manager(opts.manager), service(manager, opts.token) {}
  ServerOptions opts;
  JobManager manager;
  GsphService service;
  std::unique_ptr<grpc::Server> server;
  int port = 0;
  std::mutex mu;
  bool stopped = false;
};

ServerApp::ServerApp(ServerOptions options) {
  if (!options.manager.decodeSpec) options.manager.decodeSpec = decodeStoredSpec;
  impl_ = std::make_unique<Impl>(std::move(options));
  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  grpc::ServerBuilder builder;
  std::shared_ptr<grpc::ServerCredentials> creds;
  if (!impl_->opts.tlsCert.empty() || !impl_->opts.tlsKey.empty()) {
    if (impl_->opts.tlsCert.empty() || impl_->opts.tlsKey.empty())
      throw std::runtime_error("TLS needs both --tls-cert and --tls-key");
    grpc::SslServerCredentialsOptions ssl;
    ssl.pem_key_cert_pairs.push_back({readFile(impl_->opts.tlsKey), readFile(impl_->opts.tlsCert)});
    creds = grpc::SslServerCredentials(ssl);
  } else {
    creds = grpc::InsecureServerCredentials();
  }
  builder.AddListeningPort(impl_->opts.address, creds, &impl_->port);
  builder.RegisterService(&impl_->service);
  builder.SetMaxSendMessageSize(8 << 20);
  impl_->server = builder.BuildAndStart();
  if (!impl_->server || impl_->port == 0) {
    impl_->manager.shutdown();
    throw std::runtime_error("cannot listen on " + impl_->opts.address);
  }
  impl_->server->GetHealthCheckService()->SetServingStatus(true);
  impl_->server->GetHealthCheckService()->SetServingStatus("gsph.v1.Gsph", true);
  spdlog::info("gsphd listening on {} (port {}), data {}, {}{}", impl_->opts.address, impl_->port,
               impl_->opts.manager.dataDir.string(), creds ? (impl_->opts.tlsCert.empty() ? "plaintext" : "TLS") : "",
               impl_->opts.token.empty() ? "" : ", token required");
}

ServerApp::~ServerApp() { shutdown(); }

int ServerApp::port() const { return impl_->port; }
JobManager& ServerApp::manager() { return impl_->manager; }

void ServerApp::shutdown() {
  std::lock_guard lock(impl_->mu);
  if (impl_->stopped) return;
  impl_->stopped = true;
  spdlog::info("shutting down: checkpointing running jobs");
  impl_->server->GetHealthCheckService()->SetServingStatus(false);
  impl_->manager.shutdown();
  impl_->server->Shutdown(std::chrono::system_clock::now() + std::chrono::seconds(2));
  spdlog::info("gsphd stopped");
}

void ServerApp::wait() { impl_->server->Wait(); }

}  // namespace gsph::server
