// gsph fetch JOB -o DIR: download the job's HDF5 snapshots and XDMF sidecars.
#include <filesystem>
#include <fstream>
#include <map>

#include "commands.hpp"

namespace gsph::client {

Command addFetch(CLI::App& app, Context& ctx) {
  struct Args {
    std::string job, dir = ".";
    std::vector<std::string> files;
  };
  auto a = std::make_shared<Args>();
  CLI::App* s = app.add_subcommand("fetch", "download a job's result files");
  s->add_option("job", a->job, "job id")->required();
  s->add_option("-o,--output", a->dir, "directory to write into (created)")->capture_default_str();
  s->add_option("-f,--file", a->files, "only these files (default: all)");
  addJsonFlag(s, ctx);
  return {s, [a, &ctx] {
            namespace fs = std::filesystem;
            fs::create_directories(a->dir);
            Connection conn(ctx.conn);
            v1::FetchResultRequest req;
            req.set_job_id(a->job);
            for (const auto& f : a->files) req.add_files(f);
            std::map<std::string, std::uint64_t> written;
            std::ofstream out;
            std::string current;
            conn.fetch(req, [&](const v1::ResultChunk& c) {
              const std::string name = fs::path(c.file_name()).filename().string();  // never outside dir
              if (name != current) {
                out.close();
                out.open(fs::path(a->dir) / (name + ".part"), std::ios::binary | std::ios::trunc);
                if (!out) throw std::runtime_error("cannot write " + name + " in " + a->dir);
                current = name;
              }
              if (c.offset() != written[name]) throw std::runtime_error("chunk out of order for " + name);
              out.write(c.data().data(), static_cast<std::streamsize>(c.data().size()));
              written[name] += c.data().size();
              if (c.last()) {
                out.close();
                current.clear();
                if (written[name] != c.file_size()) throw std::runtime_error("short download of " + name);
                fs::rename(fs::path(a->dir) / (name + ".part"), fs::path(a->dir) / name);
              }
            });
            for (const auto& [name, size] : written) {
              if (ctx.json) *ctx.out << "{\"file\":\"" << (fs::path(a->dir) / name).string() << "\",\"bytes\":" << size << "}\n";
              else *ctx.out << (fs::path(a->dir) / name).string() << " (" << size << " bytes)\n";
            }
            return kOk;
          }};
}

}  // namespace gsph::client
