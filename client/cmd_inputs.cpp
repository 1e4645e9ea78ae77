// gsph upload FILE, gsph inputs, gsph delete-input ID: initial_conditions files stored on the
// server (UploadInput, ListInputs, DeleteInput).
#include "commands.hpp"

namespace gsph::client {

namespace {
void printInput(Context& ctx, const v1::InputFile& f) {
  if (ctx.json) {
    *ctx.out << toJson(f) << "\n";
    return;
  }
  *ctx.out << f.id() << "  " << f.dimension() << "-D  " << f.particle_count() << " particles  " << f.size() << " bytes  "
           << f.display_name() << "\n";
}
}  // namespace

Command addUpload(CLI::App& app, Context& ctx) {
  struct Args {
    std::string file, name;
  };
  auto a = std::make_shared<Args>();
  CLI::App* s = app.add_subcommand(
      "upload", "store an initial_conditions HDF5 file on the server (validated); prints its id for --input-id / input_file");
  s->add_option("file", a->file, "HDF5 file (docs/elastic.md)")->required()->check(CLI::ExistingFile);
  s->add_option("--name", a->name, "display name (default: the file name)");
  addJsonFlag(s, ctx);
  return {s, [a, &ctx] {
            Connection conn(ctx.conn);
            const v1::InputFile f = conn.upload(a->file, a->name);
            if (ctx.json) *ctx.out << toJson(f) << "\n";
            else *ctx.out << f.id() << "\n";
            return kOk;
          }};
}

Command addInputs(CLI::App& app, Context& ctx) {
  CLI::App* s = app.add_subcommand("inputs", "list your input files stored on the server (id, dimension, particles, size, name) and your quota");
  addJsonFlag(s, ctx);
  return {s, [&ctx] {
            Connection conn(ctx.conn);
            const v1::ListInputsResponse r = conn.inputs();
            for (const v1::InputFile& f : r.inputs()) printInput(ctx, f);  // --json: one InputFile per line
            if (ctx.json) return kOk;
            *ctx.out << r.inputs_size() << " inputs of '" << r.owner() << "': " << r.used_bytes() << " bytes stored, quota "
                     << (r.quota_bytes() == 0 ? std::string("none") : std::to_string(r.quota_bytes()) + " bytes") << "\n";
            return kOk;
          }};
}

Command addDeleteInput(CLI::App& app, Context& ctx) {
  auto id = std::make_shared<std::string>();
  CLI::App* s = app.add_subcommand("delete-input", "delete a stored input file (refused while a queued or running job uses it)");
  s->add_option("id", *id, "input id (sha256:...)")->required();
  addJsonFlag(s, ctx);
  return {s, [id, &ctx] {
            Connection conn(ctx.conn);
            printInput(ctx, conn.deleteInput(*id));
            return kOk;
          }};
}

}  // namespace gsph::client
