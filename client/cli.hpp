// The gsph command line: subcommands over a Connection. runCli is main() without the process,
// so tests can drive it. Exit codes below.
#pragma once
#include <iosfwd>
#include <string>
#include <vector>

#include "connection.hpp"

namespace gsph::client {

enum ExitCode : int {
  kOk = 0,
  kInternal = 1,     // unexpected error
  kUsage = 2,        // bad flags, unreadable or malformed spec file
  kRejected = 3,     // the server rejected the request (invalid argument, limits, not found, auth)
  kJobFailed = 4,    // the job ended FAILED or CANCELLED
  kUnreachable = 5,  // no server answered (or not serving)
};

int runCli(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

// Shared by the subcommand files.
struct Context {
  ConnectionOptions conn;
  bool json = false;
  std::ostream* out;
  std::ostream* err;
};
std::string toJson(const google::protobuf::Message& m);  // one line
const char* stateName(int state);                        // "QUEUED", ...
int exitForState(int state);                             // kOk for SUCCEEDED, else kJobFailed
// Prints events of a job until it ends; returns exitForState of the final state.
int watchJob(Context& ctx, const std::string& jobId, bool fields, unsigned stride, double interval);

}  // namespace gsph::client
