// `airpilot render results.h5 --run SEL [--leg K] --out flight.mp4`: a stored evaluation flight
// (or two, side by side with --versus) -> replayed from its recorded states, never re-simulated
// -> an MP4 and/or PNG frames. SEL is a run id, a prefix of one (any length; one that fits several
// runs is refused with their list), or key=value[,key=value] over the run's controller, seed and
// swept keys (controller=airpilot,seed=0).
#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/errors.h"
#include "envs/render/render_trajectory.h"
#include "experiments/cli/cli_common.h"
#include "experiments/config/config_loader.h"
#include "experiments/config/env_setup.h"
#include "experiments/hdf5/h5.h"
#include "experiments/results/results_file.h"

namespace airpilot {
namespace {

namespace fs = std::filesystem;

struct RenderCommandOptions {
  CommonOptions common;
  std::string file;
  std::string run;
  int leg = 0;
  std::string versus;
  int versus_leg = -1;
  std::string out;
  std::string frames;
};

// The run's attributes a selector can name.
std::map<std::string, std::string> Selectable(const h5::Group& g) {
  std::map<std::string, std::string> keys;
  const h5::Group axes = g.OpenGroup("axes");
  for (const std::string& k : axes.AttributeNames()) {
    std::string v = axes.StringAttribute(k);
    keys[k] = v;
    keys[k.substr(k.rfind('.') + 1)] = v;  // "controller" for "run.controller"
  }
  keys["controller"] = g.StringAttribute("controller");
  keys["seed"] = std::to_string(g.IntAttribute("seed"));
  return keys;
}

std::string FindRun(const h5::Group& root, const std::string& selector, const std::string& file) {
  const h5::Group runs = root.OpenGroup("runs");
  const std::vector<std::string> ids = RunIds(root);
  std::vector<std::string> hits;
  if (selector.find('=') == std::string::npos) {
    for (const std::string& id : ids) {
      // Any prefix selects: one that fits several runs is refused below with their list.
      if (id.rfind(selector, 0) == 0) hits.push_back(id);
    }
  } else {
    std::vector<std::pair<std::string, std::string>> want;
    std::stringstream parts(selector);
    for (std::string part; std::getline(parts, part, ',');) {
      const size_t eq = part.find('=');
      if (eq == std::string::npos)
        throw BadInputError("--run '" + selector + "': expected key=value[,key=value]");
      std::string value = part.substr(eq + 1);
      want.emplace_back(part.substr(0, eq), value);
    }
    for (const std::string& id : ids) {
      const auto keys = Selectable(runs.OpenGroup(id));
      bool all = true;
      for (const auto& [k, v] : want) {
        const auto it = keys.find(k);
        // Axis values are TOML text: a string value is stored with quotes.
        all = all && it != keys.end() && (it->second == v || it->second == "\"" + v + "\"");
      }
      if (all) hits.push_back(id);
    }
  }
  if (hits.size() == 1) return hits[0];
  // List what matched, or everything when nothing did.
  const std::vector<std::string>& shown = hits.empty() ? ids : hits;
  std::string listing;
  for (size_t i = 0; i < shown.size() && i < 12; ++i) {
    const h5::Group g = runs.OpenGroup(shown[i]);
    std::string axes;
    for (const auto& [k, v] : Selectable(g)) {
      if (k.find('.') != std::string::npos) axes += " " + k + "=" + v;
    }
    listing += fmt::format("\n  {}{}", shown[i], axes);
  }
  if (shown.size() > 12) listing += fmt::format("\n  ... ({} runs)", shown.size());
  throw BadInputError(fmt::format("{}: --run '{}' matches {} runs; it must match one. {}:{}", file,
                                  selector, hits.size(), hits.empty() ? "Runs" : "Matches",
                                  listing));
}

struct LoadedFlight {
  std::string id;
  std::string config_toml;
  Trajectory trajectory;
};

LoadedFlight LoadFlight(const h5::Group& root, const std::string& selector, int leg,
                        const std::string& file) {
  LoadedFlight f;
  f.id = FindRun(root, selector, file);
  const h5::Group run = root.OpenGroup("runs").OpenGroup(f.id);
  if (ReadRunStatus(run) != RunStatus::kComplete) {
    throw BadInputError(fmt::format("{}: run {} failed ({}); it has no flights", file, f.id,
                                    run.StringAttribute("error")));
  }
  const std::string name = fmt::format("leg_{}", leg);
  if (!run.Has("trajectories") || !run.OpenGroup("trajectories").Has(name)) {
    std::string stored;
    if (run.Has("trajectories")) {
      for (const std::string& n : run.OpenGroup("trajectories").Children())
        stored += " " + n.substr(4);
    }
    throw BadInputError(
        fmt::format("{}: run {} has no stored flight of leg {} (stored legs:{}); "
                    "evaluation.trajectories sets how many are kept",
                    file, f.id, leg, stored.empty() ? " none" : stored));
  }
  f.config_toml = run.ReadString("config_toml");
  f.trajectory = ReadTrajectory(run.OpenGroup("trajectories").OpenGroup(name));
  return f;
}

// Re-rendering replaces an earlier video (scripts/main.sh renders again when rerun); any other
// file under that name (a results file given by mistake, say) is not written over.
void CheckVideoOutput(const std::string& out) {
  std::error_code ec;
  if (out.empty() || !fs::exists(out, ec)) return;
  char head[8] = {0};
  std::ifstream in(out, std::ios::binary);
  in.read(head, sizeof(head));
  if (!fs::is_regular_file(out, ec) || std::string(head + 4, 4) != "ftyp") {
    throw BadInputError("--out " + out +
                        " exists and is not an MP4 video (nothing was overwritten)");
  }
}

int RunRender(const RenderCommandOptions& o) {
  if (o.out.empty() && o.frames.empty())
    throw BadInputError("give --out FILE.mp4, --frames DIR, or both");
  CheckVideoOutput(o.out);
  if (!fs::exists(o.file)) throw BadInputError(o.file + ": no such file");
  h5::File file = h5::File::OpenReadOnly(o.file);
  const h5::Group root = file.root();
  ReadHeader(root);
  const LoadedFlight main = LoadFlight(root, o.run, o.leg, o.file);
  std::optional<LoadedFlight> other;
  if (!o.versus.empty())
    other = LoadFlight(root, o.versus, o.versus_leg >= 0 ? o.versus_leg : o.leg, o.file);
  // The run's own [render] settings, then --config and --set on top.
  RunConfig config;
  std::vector<config::Section> sections = RunSections(config);
  // A mission's config also holds its [planner] and [mission] tables, which rendering ignores.
  config::LoadConfigText(main.config_toml, o.file + ":/runs/" + main.id + "/config_toml", {},
                         sections, {"planner", "mission"});
  config::LoadConfig(o.common.config, o.common.sets, sections);
  std::shared_ptr<const QuadrotorModel> model = LoadModel(config.env);
  render::RenderOutputs outputs{o.out, o.frames};
  const render::RenderReport r =
      other ? render::RenderSideBySide(*model, main.trajectory, other->trajectory,
                                       config.render.video, outputs)
            : render::RenderTrajectory(*model, main.trajectory, config.render.video, outputs);
  if (o.common.json) {
    fmt::print(
        "{{\"run\": \"{}\", \"leg\": {}, \"frames\": {}, \"video_seconds\": {}, \"wall_s\": {}, "
        "\"frames_per_second\": {}, \"out\": \"{}\", \"frames_dir\": \"{}\", \"gl_renderer\": "
        "\"{}\"}}\n",
        main.id, o.leg, r.frames, r.video_seconds, r.wall_seconds, r.frames_per_second, o.out,
        o.frames, r.gl_renderer);
  } else {
    fmt::print(
        "rendered run {} leg {}{}: {} frames ({:.1f} s of flight) in {:.1f} s ({:.1f} frames/s, "
        "{}){}{}\n",
        main.id, o.leg, other ? " beside run " + other->id : "", r.frames, r.video_seconds,
        r.wall_seconds, r.frames_per_second, r.gl_renderer, o.out.empty() ? "" : " -> " + o.out,
        o.frames.empty() ? "" : " + frames in " + o.frames);
  }
  return kExitOk;
}

}  // namespace

void RegisterRenderCommand(CLI::App& app, int* exit_code) {
  auto o = std::make_shared<RenderCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "render", "render a stored flight (replayed, not re-simulated) to MP4 / PNG");
  cmd->add_option("file", o->file, "results file (HDF5)")->required();
  AddCommonOptions(cmd, o->common);
  cmd->add_option("--run", o->run,
                  "run id, an id prefix of any length that fits one run, or key=value[,key=value] "
                  "(e.g. controller=airpilot,seed=0,targets=fixed)")
      ->required();
  cmd->add_option("--leg", o->leg, "stored evaluation flight (leg) of the run")
      ->check(CLI::Range(0, 1000000));
  cmd->add_option("--versus", o->versus, "a second run, rendered beside the first (side by side)");
  cmd->add_option("--versus-leg", o->versus_leg, "its leg (default: --leg)")
      ->check(CLI::Range(0, 1000000));
  cmd->add_option("--out", o->out, "MP4 to write (H.264, yuv420p)")->check(NonEmptyPath());
  cmd->add_option("--frames", o->frames, "folder for PNG frames")->check(NonEmptyPath());
  cmd->callback(
      [o, exit_code] { *exit_code = RunGuarded("render", [&] { return RunRender(*o); }); });
}

}  // namespace airpilot
