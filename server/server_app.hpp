// A running gsphd: job manager plus gRPC server (health, reflection, optional TLS and token).
// gRPC types stay behind the pimpl so that main and tests need not include gRPC headers.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "job_manager.hpp"
#include "tokens.hpp"

namespace gsph::server {

struct ServerOptions {
  std::string address = "127.0.0.1:50051";  // port 0: pick a free one (see port())
  std::string token;                        // non-empty: require "authorization: Bearer <token>" (named "default")
  std::vector<TokenGrant> tokens;           // more tokens, each with its name and quota (--tokens-file)
  std::uint64_t inputQuotaBytes = 4ull << 30;  // stored input bytes per token name unless its grant says; 0: no limit
  std::string tlsCert, tlsKey;              // PEM files; both set: TLS
  bool insecure = false;                    // allow a non-loopback address without a token
  int maxMessageBytes = 1 << 20;            // largest request message accepted
  int maxStreamsPerClient = 64;             // open WatchJob / FetchResult / UploadInput streams per client host
  int maxThreads = 512;                     // RPC threads (gRPC resource quota); beyond: RESOURCE_EXHAUSTED
  std::uint64_t maxInputBytes = 256ull << 20;  // largest UploadInput file
  ManagerConfig manager;
};

// True for 127.0.0.0/8, ::1 and localhost (host:port, [v6]:port or unix: addresses).
bool isLoopbackAddress(const std::string& address);

class ServerApp {
 public:
  explicit ServerApp(ServerOptions options);  // throws std::runtime_error if it cannot listen
  ~ServerApp();                               // shutdown()
  int port() const;
  JobManager& manager();
  // Stops accepting jobs, checkpoints running ones, ends open streams, stops the server. Idempotent.
  void shutdown();
  void wait();  // until the server stops

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gsph::server
