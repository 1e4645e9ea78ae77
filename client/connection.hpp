// The client's view of a gsphd: one call per RPC, gRPC hidden behind a pimpl. A failed call
// throws RpcError with the gRPC status code and message.
#pragma once
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "gsph/v1/gsph.pb.h"

namespace gsph::client {

struct ConnectionOptions {
  std::string server = "127.0.0.1:50051";
  std::string token;
  std::string caCert;   // PEM file: connect with TLS
  double timeoutS = 30;  // per unary call
};

class RpcError : public std::runtime_error {
 public:
  RpcError(int code, const std::string& message) : std::runtime_error(message), code_(code) {}
  int code() const { return code_; }  // grpc::StatusCode
  bool unreachable() const { return code_ == 14 || code_ == 4; }  // UNAVAILABLE, DEADLINE_EXCEEDED

 private:
  int code_;
};

class Connection {
 public:
  explicit Connection(const ConnectionOptions& options);
  ~Connection();

  v1::Job submit(const v1::SubmitJobRequest& req);
  v1::Job get(const std::string& jobId);
  v1::ListJobsResponse list(const v1::ListJobsRequest& req);
  v1::Job cancel(const std::string& jobId);
  v1::Job resume(const std::string& jobId);  // ResumeJob: a FAILED job goes on from its checkpoint
  // Calls onEvent for each event until the stream ends (or onEvent returns false).
  void watch(const v1::WatchJobRequest& req, const std::function<bool(const v1::JobEvent&)>& onEvent);
  void fetch(const v1::FetchResultRequest& req, const std::function<void(const v1::ResultChunk&)>& onChunk);
  v1::AnalyzeStabilityResponse analyzeStability(const v1::AnalyzeStabilityRequest& req);
  v1::ListScenesResponse scenes();
  v1::ListSchemesResponse schemes();
  // Streams the file at path to UploadInput (chunks of 256 KiB; displayName empty: the file name).
  v1::InputFile upload(const std::string& path, const std::string& displayName = "");
  v1::ListInputsResponse inputs();
  v1::InputFile deleteInput(const std::string& inputId);
  // grpc.health.v1 Check: true when SERVING.
  bool healthy(const std::string& service, std::string* status);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gsph::client
