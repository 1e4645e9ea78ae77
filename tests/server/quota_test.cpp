// Tokens with names and quotas: each name sees and deletes only its own inputs, a file uploaded
// by two names is stored once and counts for each, an upload past a quota is refused with
// nothing left on disk; the tokens file's errors name the line and the field.
#include <fstream>

#include "tokens.hpp"
#include "upload_rpc.hpp"
#include "upload_util.hpp"

namespace gsph::server::svctest {
namespace {

using gsph::testing::BodyFault;
using gsph::testing::filesUnder;
using gsph::testing::readBytes;
using gsph::testing::writeBody;

const std::string kAlice = "alice-secret-0123456789", kBob = "bob-secret-0123456789ab";

class QuotaIntegration : public ::testing::Test {
 protected:
  fs::path inputs() const { return tmp.path() / "data" / "inputs"; }
  std::string body(const std::string& name, double shift) {
    const fs::path p = tmp.path() / name;
    writeBody(p, BodyFault::None, 16, shift);
    return readBytes(p);
  }
  std::vector<std::string> stored() const {
    std::vector<std::string> f = filesUnder(inputs());
    std::sort(f.begin(), f.end());
    return f;
  }
  gsph::testing::TempDir tmp;
};

TEST_F(QuotaIntegration, EachNameHoldsItsOwnInputsWithinItsQuota) {
  const std::string a = body("a.h5", 0), b = body("b.h5", 0.01);
  ASSERT_EQ(a.size(), b.size());
  ServerOptions o = options(tmp.path() / "data");
  // alice may store one body and a half; bob has the server's default, no limit.
  o.tokens = {{"alice", kAlice, a.size() + a.size() / 2}, {"bob", kBob, 0}};
  o.inputQuotaBytes = 0;
  Server server(o);

  const Sent first = upload(*server.stub, "a.h5", a, -1, 100, 0, kAlice);
  ASSERT_TRUE(first.status.ok()) << first.status.error_message();
  const std::vector<std::string> one = stored();
  ASSERT_EQ(one.size(), 2u);  // the file and its sidecar
  // New content past the quota: refused, naming the quota, nothing new on disk.
  const Sent over = upload(*server.stub, "b.h5", b, -1, 100, 0, kAlice);
  EXPECT_EQ(over.status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_NE(over.status.error_message().find("quota"), std::string::npos) << over.status.error_message();
  EXPECT_EQ(stored(), one);
  // The content alice holds already: accepted again, nothing more counted.
  EXPECT_TRUE(upload(*server.stub, "again.h5", a, -1, 100, 0, kAlice).status.ok());
  v1::ListInputsResponse la = listInputsOf(*server.stub, kAlice);
  EXPECT_EQ(la.owner(), "alice");
  EXPECT_EQ(la.used_bytes(), a.size());
  EXPECT_EQ(la.quota_bytes(), a.size() + a.size() / 2);
  ASSERT_EQ(la.inputs_size(), 1);

  // bob sees nothing of alice's; his upload of the same bytes is stored once, held by both.
  EXPECT_TRUE(listInputs(*server.stub, kBob).empty());
  EXPECT_EQ(deleteInput(*server.stub, first.file.id(), kBob).error_code(), grpc::StatusCode::NOT_FOUND);
  const Sent shared = upload(*server.stub, "mine.h5", a, -1, 100, 0, kBob);
  ASSERT_TRUE(shared.status.ok()) << shared.status.error_message();
  EXPECT_EQ(shared.file.id(), first.file.id());
  EXPECT_EQ(stored(), one);
  EXPECT_EQ(listInputsOf(*server.stub, kBob).used_bytes(), a.size());
  EXPECT_TRUE(upload(*server.stub, "b.h5", b, -1, 100, 0, kBob).status.ok());  // bob has no limit
  EXPECT_EQ(listInputs(*server.stub, kBob).size(), 2u);
  EXPECT_EQ(listInputs(*server.stub, kAlice).size(), 1u);

  // alice lets go: the file stays for bob; bob lets go: it is gone.
  EXPECT_TRUE(deleteInput(*server.stub, first.file.id(), kAlice).ok());
  EXPECT_TRUE(listInputs(*server.stub, kAlice).empty());
  EXPECT_EQ(listInputsOf(*server.stub, kAlice).used_bytes(), 0u);
  EXPECT_EQ(deleteInput(*server.stub, first.file.id(), kAlice).error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_TRUE(fs::exists(inputs() / ("sha256-" + first.file.id().substr(7) + ".h5")));
  EXPECT_TRUE(deleteInput(*server.stub, first.file.id(), kBob).ok());
  EXPECT_FALSE(fs::exists(inputs() / ("sha256-" + first.file.id().substr(7) + ".h5")));
  EXPECT_EQ(stored().size(), 2u);  // bob's other body
  // Now within alice's quota again.
  EXPECT_TRUE(upload(*server.stub, "b.h5", b, -1, 100, 0, kAlice).status.ok());
  // A token the server does not know.
  EXPECT_EQ(upload(*server.stub, "a.h5", a, -1, 100, 0, "mallory-0123456789abcd").status.error_code(),
            grpc::StatusCode::UNAUTHENTICATED);
}

TEST_F(QuotaIntegration, FileLargerThanTheQuotaIsRefusedAtOnce) {
  const std::string a = body("a.h5", 0);
  ServerOptions o = options(tmp.path() / "data");
  o.token = "single-token-0123456789";
  o.inputQuotaBytes = a.size() - 1;  // --token is the name "default" with the server's quota
  Server server(o);
  const Sent s = upload(*server.stub, "a.h5", a, -1, 100, 0, o.token);
  EXPECT_EQ(s.status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_NE(s.status.error_message().find("quota of 'default'"), std::string::npos) << s.status.error_message();
  EXPECT_EQ(filesUnder(inputs()), std::vector<std::string>{});
}

std::string tokensError(const std::string& text, const fs::path& file) {
  std::ofstream(file) << text;
  try {
    readTokensFile(file);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(TokensFile, ReadsNamesSecretsAndQuotas) {
  gsph::testing::TempDir tmp;
  const fs::path f = tmp.path() / "tokens";
  std::ofstream(f) << "# name secret quota\nalice " << kAlice << " 1000  # a comment\n\nbob " << kBob << "\n";
  const std::vector<TokenGrant> g = readTokensFile(f);
  ASSERT_EQ(g.size(), 2u);
  EXPECT_EQ(g[0].name, "alice");
  EXPECT_EQ(g[0].secret, kAlice);
  EXPECT_EQ(g[0].quotaBytes, 1000u);
  EXPECT_EQ(g[1].name, "bob");
  EXPECT_EQ(g[1].quotaBytes, 0u);
}

TEST(TokensFile, MalformedLinesNameTheLineAndField) {
  gsph::testing::TempDir tmp;
  const fs::path f = tmp.path() / "tokens";
  EXPECT_NE(tokensError("alice\n", f).find("line 1: SECRET missing"), std::string::npos);
  EXPECT_NE(tokensError("\nalice short\n", f).find("line 2: SECRET must have at least 16"), std::string::npos);
  EXPECT_NE(tokensError("a/b " + kAlice + "\n", f).find("NAME must be"), std::string::npos);
  EXPECT_NE(tokensError("alice " + kAlice + " -5\n", f).find("QUOTA_BYTES"), std::string::npos);
  EXPECT_NE(tokensError("alice " + kAlice + " 1 extra\n", f).find("4 fields"), std::string::npos);
  EXPECT_NE(tokensError("alice " + kAlice + "\nalice " + kBob + "\n", f).find("appears twice"), std::string::npos);
  EXPECT_NE(tokensError("alice " + kAlice + "\nbob " + kAlice + "\n", f).find("used by another name"), std::string::npos);
  EXPECT_NE(tokensError("# nothing\n", f).find("no token"), std::string::npos);
}

}  // namespace
}  // namespace gsph::server::svctest
