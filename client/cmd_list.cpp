// gsph list [--state S]...: jobs, newest first, following pages.
#include <algorithm>

#include "commands.hpp"

namespace gsph::client {

Command addList(CLI::App& app, Context& ctx) {
  struct Args {
    std::vector<std::string> states;
    unsigned pageSize = 100;
    unsigned limit = 0;
  };
  auto a = std::make_shared<Args>();
  CLI::App* s = app.add_subcommand("list", "list jobs, newest first");
  s->add_option("--state", a->states, "only these states (queued, running, succeeded, failed, cancelled)");
  s->add_option("--page-size", a->pageSize, "jobs per request")->capture_default_str();
  s->add_option("--limit", a->limit, "stop after this many jobs (0: all)");
  addJsonFlag(s, ctx);
  return {s, [a, &ctx] {
            v1::ListJobsRequest req;
            req.set_page_size(a->pageSize);
            for (std::string st : a->states) {
              std::transform(st.begin(), st.end(), st.begin(), ::toupper);
              v1::JobState v;
              if (!v1::JobState_Parse("JOB_STATE_" + st, &v) || v == v1::JOB_STATE_UNSPECIFIED)
                throw UsageError("--state: unknown state '" + st + "'");
              req.add_states(v);
            }
            Connection conn(ctx.conn);
            unsigned shown = 0;
            do {
              const v1::ListJobsResponse r = conn.list(req);
              for (const v1::Job& j : r.jobs()) {
                if (a->limit && shown == a->limit) return kOk;
                printJob(ctx, j);
                ++shown;
              }
              req.set_page_token(r.next_page_token());
            } while (!req.page_token().empty());
            return kOk;
          }};
}

}  // namespace gsph::client
