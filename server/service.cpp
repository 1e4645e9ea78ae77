// The gsph.v1.Gsph service (transport only: authorize -> convert -> job manager -> map status)
// and ServerApp, which builds the gRPC server around it.
#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/grpcpp.h>
#include <grpcpp/health_check_service_interface.h>
#include <spdlog/spdlog.h>

#include <grpcpp/resource_quota.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <type_traits>
#include <sstream>

#include "convert.hpp"
#include "gsph/errors.hpp"
#include "gsph/v1/gsph.grpc.pb.h"
#include "input_store.hpp"
#include "server_app.hpp"
#include "status.hpp"

namespace gsph::server {

namespace {

constexpr std::size_t kChunkBytes = 1 << 20;  // FetchResult chunks: at most 1 MiB

class GsphService final : public v1::Gsph::Service {
 public:
  GsphService(JobManager& jobs, InputStore& inputs, std::vector<TokenGrant> grants, std::uint64_t defaultQuota,
              int maxStreamsPerClient)
      : jobs_(jobs), inputs_(inputs), grants_(std::move(grants)), defaultQuota_(defaultQuota), maxStreams_(maxStreamsPerClient) {
    for (TokenGrant& g : grants_) {
      g.secret = "Bearer " + g.secret;
      if (g.quotaBytes == 0) g.quotaBytes = defaultQuota_;
    }
  }

  grpc::Status SubmitJob(grpc::ServerContext* ctx, const v1::SubmitJobRequest* req, v1::Job* out) override {
    return call(ctx, "SubmitJob", [&] {
      const RunSpec spec = toRunSpec(req->spec());
      if (req->dry_run()) {
        toProto(jobs_.dryRun(spec, specToJson(req->spec()), req->spec().limits().max_wall_time_s(), req->strict()), out);
        out->set_state(v1::JOB_STATE_UNSPECIFIED);
        return grpc::Status::OK;
      }
      const JobRecord r = jobs_.submit(spec, specToJson(req->spec()), req->request_id(),
                                       req->spec().limits().max_wall_time_s(), req->strict());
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

  grpc::Status ResumeJob(grpc::ServerContext* ctx, const v1::ResumeJobRequest* req, v1::Job* out) override {
    return call(ctx, "ResumeJob", [&] {
      toProto(jobs_.resume(req->job_id()), out);
      spdlog::info("resume requested for {}", req->job_id());
      return grpc::Status::OK;
    });
  }

  grpc::Status WatchJob(grpc::ServerContext* ctx, const v1::WatchJobRequest* req,
                        grpc::ServerWriter<v1::JobEvent>* writer) override {
    return call(ctx, "WatchJob", [&] {
      const StreamSlot slot(*this, ctx->peer());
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
      const StreamSlot slot(*this, ctx->peer());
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

  grpc::Status UploadInput(grpc::ServerContext* ctx, grpc::ServerReader<v1::UploadInputChunk>* reader,
                           v1::InputFile* out) override {
    return call(ctx, "UploadInput", [&](const InputOwner& owner) {
      const StreamSlot slot(*this, ctx->peer());
      v1::UploadInputChunk chunk;
      if (!reader->Read(&chunk) || !chunk.has_metadata())
        throw InvalidArgument("metadata", "the first chunk of an upload must carry the metadata (display_name, total_size)");
      auto upload = inputs_.begin(owner, chunk.metadata().display_name(), chunk.metadata().total_size());
      while (reader->Read(&chunk)) {
        if (chunk.has_metadata()) throw InvalidArgument("metadata", "only the first chunk may carry metadata");
        upload->append(chunk.data().data(), chunk.data().size());
      }
      if (ctx->IsCancelled()) return grpc::Status(grpc::StatusCode::CANCELLED, "upload cancelled");
      inputToProto(upload->finish(), out);
      spdlog::info("stored input {} for {} ({} bytes, {} particles)", out->id(), owner.name, out->size(), out->particle_count());
      return grpc::Status::OK;
    });
  }

  grpc::Status ListInputs(grpc::ServerContext* ctx, const v1::ListInputsRequest*, v1::ListInputsResponse* out) override {
    return call(ctx, "ListInputs", [&](const InputOwner& owner) {
      for (const StoredInput& s : inputs_.list(owner.name)) inputToProto(s, out->add_inputs());
      out->set_owner(owner.name);
      out->set_used_bytes(inputs_.usedBytes(owner.name));
      out->set_quota_bytes(owner.quotaBytes);
      return grpc::Status::OK;
    });
  }

  grpc::Status DeleteInput(grpc::ServerContext* ctx, const v1::DeleteInputRequest* req, v1::InputFile* out) override {
    return call(ctx, "DeleteInput", [&](const InputOwner& owner) {
      const std::string& id = req->input_id();
      const std::filesystem::path file = inputPath(inputs_.dataDir(), id, "input_id");
      bool removedFiles = false;
      inputToProto(inputs_.remove(owner.name, id, [&](const std::function<void()>& removal) { jobs_.withInputUnused(file, removal); },
                                  removedFiles),
                   out);
      spdlog::info("{} deleted input {}{}", owner.name, id, removedFiles ? "" : " (still held by other tokens)");
      return grpc::Status::OK;
    });
  }

 private:
  static void inputToProto(const StoredInput& s, v1::InputFile* out) {
    out->set_id(s.id);
    out->set_display_name(s.displayName);
    out->set_size(s.size);
    out->set_particle_count(s.particles);
    out->set_dimension(static_cast<std::uint32_t>(s.dimension));
    out->set_created_unix_s(s.created);
  }

  // Token check, error mapping and logging shared by every RPC. f takes the caller's InputOwner
  // (its token's name and quota; "default" on a server without tokens) where it asks for it.
  template <class F>
  grpc::Status call(grpc::ServerContext* ctx, const char* name, F&& f) {
    InputOwner owner{"default", defaultQuota_};
    if (!grants_.empty()) {
      const auto& md = ctx->client_metadata();
      auto it = md.find("authorization");
      const TokenGrant* match = nullptr;
      if (it != md.end())
        for (const TokenGrant& g : grants_)  // every grant compared, in time independent of the match
          if (constantTimeEqual(std::string_view(it->second.data(), it->second.size()), g.secret)) match = &g;
      if (!match) {
        spdlog::warn("{}: rejected call from {} without a valid token", name, ctx->peer());
        return {grpc::StatusCode::UNAUTHENTICATED, "missing or wrong bearer token (metadata 'authorization')"};
      }
      owner = {match->name, match->quotaBytes};
    }
    grpc::Status st = guarded([&] {
      if constexpr (std::is_invocable_v<F, const InputOwner&>) return f(owner);
      else return f();
    });
    if (!st.ok() && st.error_code() != grpc::StatusCode::CANCELLED)
      spdlog::info("{}: {} {}", name, int(st.error_code()), st.error_message());
    return st;
  }

  // Time independent of where the strings differ; only the length of the expected value leaks.
  static bool constantTimeEqual(std::string_view given, std::string_view expected) {
    unsigned char diff = given.size() == expected.size() ? 0 : 1;
    for (std::size_t i = 0; i < expected.size(); ++i)
      diff |= static_cast<unsigned char>((i < given.size() ? given[i] : 0) ^ expected[i]);
    return diff == 0;
  }

  // One open server stream of a client host (the peer address without its port); more than
  // maxStreams_ at once gives RESOURCE_EXHAUSTED.
  class StreamSlot {
   public:
    StreamSlot(GsphService& s, const std::string& peer) : s_(s), host_(peer.substr(0, peer.rfind(':'))) {
      std::lock_guard l(s_.streamsMu_);
      int& n = s_.streams_[host_];
      if (n >= s_.maxStreams_) {
        if (n == 0) s_.streams_.erase(host_);
        throw ResourceExhausted("streams", "this client has " + std::to_string(n) +
                                               " open WatchJob / FetchResult / UploadInput streams, the limit is " +
                                               std::to_string(s_.maxStreams_));
      }
      ++n;
    }
    ~StreamSlot() {
      std::lock_guard l(s_.streamsMu_);
      if (--s_.streams_[host_] <= 0) s_.streams_.erase(host_);
    }
    StreamSlot(const StreamSlot&) = delete;
    StreamSlot& operator=(const StreamSlot&) = delete;

   private:
    GsphService& s_;
    std::string host_;
  };

  JobManager& jobs_;
  InputStore& inputs_;
  std::vector<TokenGrant> grants_;  // secrets held as "Bearer <secret>"
  std::uint64_t defaultQuota_;
  int maxStreams_;
  std::mutex streamsMu_;
  std::map<std::string, int> streams_;
};

// A clear error before anything is opened: the data directory must exist (or be creatable) and
// take a new file.
void checkDataDir(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("data directory '" + dir.string() + "' cannot be created: " + ec.message());
  const std::filesystem::path probe = dir / ".gsphd-write-test";
  {
    std::ofstream out(probe, std::ios::trunc);
    out << "gsphd";
    out.flush();
    if (!out) {
      const std::string why = std::strerror(errno);
      std::filesystem::remove(probe, ec);
      throw std::runtime_error("data directory '" + dir.string() + "' is not writable: " + why);
    }
  }
  std::filesystem::remove(probe, ec);
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

struct ServerApp::Impl {
  explicit Impl(ServerOptions o)
      : opts(std::move(o)),
        manager(opts.manager),
        inputs(opts.manager.dataDir, opts.maxInputBytes),
        service(manager, inputs, allGrants(opts), opts.inputQuotaBytes, opts.maxStreamsPerClient) {}
  static std::vector<TokenGrant> allGrants(const ServerOptions& o) {
    std::vector<TokenGrant> g;
    if (!o.token.empty()) g.push_back({"default", o.token, 0});
    for (const TokenGrant& t : o.tokens) {
      if (t.name == "default" && !o.token.empty())
        throw std::runtime_error("--tokens-file: the name 'default' is taken by --token");
      g.push_back(t);
    }
    return g;
  }
  ServerOptions opts;
  JobManager manager;
  InputStore inputs;
  GsphService service;
  std::unique_ptr<grpc::Server> server;
  int port = 0;
  std::mutex mu;
  bool stopped = false;
};

bool isLoopbackAddress(const std::string& address) {
  if (address.rfind("unix:", 0) == 0) return true;  // a local socket file
  std::string host = address;
  if (!host.empty() && host.front() == '[') {
    host = host.substr(1, host.find(']') == std::string::npos ? std::string::npos : host.find(']') - 1);
  } else if (std::count(host.begin(), host.end(), ':') == 1) {
    host = host.substr(0, host.find(':'));
  }
  if (host == "localhost" || host == "::1") return true;
  unsigned a = 0, b = 0, c = 0, d = 0;
  char tail = 0;
  return std::sscanf(host.c_str(), "%u.%u.%u.%u%c", &a, &b, &c, &d, &tail) == 4 && a == 127 && b < 256 && c < 256 && d < 256;
}

ServerApp::ServerApp(ServerOptions options) {
  // A token travels in every call; without one, anyone who reaches the port may submit jobs.
  const bool anyToken = !options.token.empty() || !options.tokens.empty();
  if (!isLoopbackAddress(options.address) && !anyToken && !options.insecure)
    throw std::runtime_error("refusing to listen on the non-loopback address " + options.address +
                             " without a token: set --token (or GSPH_TOKEN), or pass --insecure to allow anyone "
                             "who can reach the port");
  if (!isLoopbackAddress(options.address) && anyToken && options.tlsCert.empty())
    spdlog::warn("the token travels in plain text on {}: add --tls-cert and --tls-key", options.address);
  if (options.maxMessageBytes < 1024 || options.maxStreamsPerClient < 1 || options.maxThreads < 4)
    throw std::runtime_error("limits: max message size >= 1024 bytes, streams per client >= 1, threads >= 4");
  checkDataDir(options.manager.dataDir);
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
  builder.SetMaxReceiveMessageSize(impl_->opts.maxMessageBytes);
  builder.AddChannelArgument(GRPC_ARG_MAX_CONCURRENT_STREAMS, 2 * impl_->opts.maxStreamsPerClient);
  grpc::ResourceQuota quota("gsphd");
  quota.SetMaxThreads(impl_->opts.maxThreads);
  builder.SetResourceQuota(quota);
  impl_->server = builder.BuildAndStart();
  if (!impl_->server || impl_->port == 0) {
    impl_->manager.shutdown();
    throw std::runtime_error("cannot listen on " + impl_->opts.address);
  }
  impl_->server->GetHealthCheckService()->SetServingStatus(true);
  impl_->server->GetHealthCheckService()->SetServingStatus("gsph.v1.Gsph", true);
  spdlog::info("gsphd listening on {} (port {}), data {}, {}{}", impl_->opts.address, impl_->port,
               impl_->opts.manager.dataDir.string(), creds ? (impl_->opts.tlsCert.empty() ? "plaintext" : "TLS") : "",
               impl_->opts.token.empty() && impl_->opts.tokens.empty() ? "" : ", token required");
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
