#include "experiments/results/results_file.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include "airpilot_git_commit.h"
#include "common/errors.h"
#include "experiments/results/record_fields.h"
#include "experiments/results/table_writer.h"

namespace airpilot {
namespace {

constexpr const char* kFormat = "airpilot-results";

template <class T>
const T& Self(const T& r) {
  return r;
}
const LegMetrics& LegOf(const LegRecord& r) { return r.leg; }
const EvaluationSummary& SummaryOf(const EvalRecord& r) { return r.summary; }

template <class Row>
std::vector<double> ColumnOf(const std::vector<Row>& rows, double (*get)(const Row&)) {
  std::vector<double> column;
  column.reserve(rows.size());
  for (const Row& r : rows) column.push_back(get(r));
  return column;
}

// Reads a table's columns back into records through the same field list.
template <class Record, class Row>
void ReadFields(const h5::Group& table, const std::vector<Field<Record>>& fields,
                std::vector<Row>& rows, Record& (*of)(Row&), const std::string& prefix = "") {
  const size_t n = static_cast<size_t>(table.IntAttribute("rows"));
  rows.resize(n);
  for (const Field<Record>& f : fields) {
    const h5::Array<double> column = table.ReadDoubles(prefix + f.name);
    if (column.values.size() != n) {
      throw std::runtime_error(table.file() + ":" + table.path() + "/" + prefix + f.name +
                               ": column length differs from the table's rows");
    }
    for (size_t i = 0; i < n; ++i) f.set(of(rows[i]), column.values[i]);
  }
}

template <class T>
T& MutableSelf(T& r) {
  return r;
}
LegMetrics& MutableLegOf(LegRecord& r) { return r.leg; }
EvaluationSummary& MutableSummaryOf(EvalRecord& r) { return r.summary; }

void WriteSummaryAttributes(h5::Group& group, const EvaluationSummary& s) {
  for (const auto& f : SummaryFields()) group.SetAttribute(f.name, f.get(s));
}

EvaluationSummary ReadSummaryAttributes(const h5::Group& group) {
  EvaluationSummary s;
  for (const auto& f : SummaryFields()) {
    // A file written before a rate existed (diverged_rate, invalid_action_rate) still reports:
    // the missing value is NaN, unknown rather than 0. A missing count stays an error.
    if (f.kind == FieldKind::kReal && !group.HasAttribute(f.name)) {
      f.set(s, std::numeric_limits<double>::quiet_NaN());
      continue;
    }
    f.set(s, group.DoubleAttribute(f.name));
  }
  return s;
}

void WriteTraining(h5::Group& run, const TrainingCurves& c) {
  h5::Group g = run.CreateGroup("training");
  {
    TableWriter t(g, "episodes", c.episodes.size(), "every training episode as it ended");
    t.Fields(EpisodeFields(), c.episodes, &Self<EpisodeRecord>);
    t.Finish();
  }
  {
    TableWriter t(g, "legs", c.legs.size(), "every training leg as it ended, with its mean gains");
    t.Column("timestep",
             ColumnOf<LegRecord>(c.legs, [](const LegRecord& r) { return double(r.timestep); }),
             "steps", "env steps of the run when the leg ended");
    t.Column("env", ColumnOf<LegRecord>(c.legs, [](const LegRecord& r) { return double(r.env); }),
             "", "index of the env in the VecEnv");
    t.Fields(LegFields(), c.legs, &LegOf);
    t.Column("mean_kp", ColumnOf<LegRecord>(c.legs, [](const LegRecord& r) { return r.mean_kp; }),
             "1/s", "Kp flown, mean over the leg");
    t.Column("mean_ki", ColumnOf<LegRecord>(c.legs, [](const LegRecord& r) { return r.mean_ki; }),
             "1/s^2", "Ki flown, mean over the leg");
    t.Column("mean_kd", ColumnOf<LegRecord>(c.legs, [](const LegRecord& r) { return r.mean_kd; }),
             "", "Kd flown, mean over the leg");
    t.Finish();
  }
  {
    TableWriter t(
        g, "evaluations", c.evaluations.size(),
        "the deterministic policy on train.eval_episodes targets every train.eval_interval steps");
    t.Column(
        "timestep",
        ColumnOf<EvalRecord>(c.evaluations, [](const EvalRecord& r) { return double(r.timestep); }),
        "steps", "env steps of the run at the evaluation");
    t.Fields(SummaryFields(), c.evaluations, &SummaryOf);
    t.Finish();
  }
  {
    TableWriter t(g, "updates", c.updates.size(), "PPO statistics after every rollout and update");
    t.Fields(UpdateFields(), c.updates, &Self<agents::PpoStats>);
    t.Finish();
  }
}

TrainingCurves ReadTraining(const h5::Group& run) {
  const h5::Group g = run.OpenGroup("training");
  TrainingCurves c;
  ReadFields(g.OpenGroup("episodes"), EpisodeFields(), c.episodes, &MutableSelf<EpisodeRecord>);
  const h5::Group legs = g.OpenGroup("legs");
  ReadFields(legs, LegFields(), c.legs, &MutableLegOf);
  const auto column = [&](const h5::Group& t, const char* name) {
    return t.ReadDoubles(name).values;
  };
  const std::vector<double> ts = column(legs, "timestep"), env = column(legs, "env"),
                            kp = column(legs, "mean_kp"), ki = column(legs, "mean_ki"),
                            kd = column(legs, "mean_kd");
  for (size_t i = 0; i < c.legs.size(); ++i) {
    c.legs[i].timestep = static_cast<int64_t>(ts[i]);
    c.legs[i].env = static_cast<int>(env[i]);
    c.legs[i].mean_kp = kp[i];
    c.legs[i].mean_ki = ki[i];
    c.legs[i].mean_kd = kd[i];
  }
  const h5::Group evals = g.OpenGroup("evaluations");
  ReadFields(evals, SummaryFields(), c.evaluations, &MutableSummaryOf);
  const std::vector<double> ets = column(evals, "timestep");
  for (size_t i = 0; i < c.evaluations.size(); ++i)
    c.evaluations[i].timestep = static_cast<int64_t>(ets[i]);
  ReadFields(g.OpenGroup("updates"), UpdateFields(), c.updates, &MutableSelf<agents::PpoStats>);
  return c;
}

// Rows of fixed-size vectors -> one (N, K) dataset.
template <class Get>
std::vector<double> Rows(const std::vector<TrajectorySample>& samples, int k, Get get) {
  std::vector<double> out;
  out.reserve(samples.size() * k);
  for (const TrajectorySample& s : samples) {
    const auto v = get(s);
    for (int i = 0; i < k; ++i) out.push_back(v[i]);
  }
  return out;
}

// The leg number in a stored flight's name ("leg_3" -> 3); a damaged name is bad input naming the
// file and the group (std::stoi alone would throw std::invalid_argument: an internal error).
int LegOfFlight(const h5::Group& flights, const std::string& name) {
  const size_t underscore = name.find('_');
  const std::string digits = underscore == std::string::npos ? "" : name.substr(underscore + 1);
  size_t used = 0;
  int leg = -1;
  try {
    leg = std::stoi(digits, &used);
  } catch (const std::logic_error&) {  // std::invalid_argument, std::out_of_range
    used = 0;
  }
  if (digits.empty() || used != digits.size() || leg < 0) {
    throw BadInputError(fmt::format("{}:{}/{}: a stored flight's name is not leg_<number>",
                                    flights.file(), flights.path(), name));
  }
  return leg;
}

std::vector<double> CheckedRows(const h5::Group& g, const std::string& name, size_t n, size_t k) {
  h5::Array<double> a = g.ReadDoubles(name);
  const bool ok = (k == 1 && a.shape.size() == 1 && a.shape[0] == n) ||
                  (a.shape.size() == 2 && a.shape[0] == n && a.shape[1] == k);
  if (!ok) {
    throw BadInputError(
        fmt::format("{}:{}/{}: expected {} x {} values", g.file(), g.path(), name, n, k));
  }
  return std::move(a.values);
}

}  // namespace

std::string SoftwareVersion() { return AIRPILOT_VERSION; }
std::string GitCommit() { return AIRPILOT_GIT_COMMIT; }

void WriteHeader(h5::Group& root, const ResultsHeader& h) {
  root.SetAttribute("format", kFormat);
  root.SetAttribute("format_version", int64_t{kResultsFormatVersion});
  root.SetAttribute("sweep_id", h.sweep_id);
  root.SetAttribute("sweep_name", h.sweep_name);
  root.SetAttribute("software_version", h.software_version);
  root.SetAttribute("git_commit", h.git_commit);
  root.SetAttribute("shard", h.shard);
  root.SetAttribute("runs_planned", h.runs_planned);
  if (root.Has("sweep_config_toml")) root.Remove("sweep_config_toml");
  root.WriteString("sweep_config_toml", h.sweep_config_toml,
                   "the resolved sweep: base config and [sweep] table (TOML)");
  if (!root.Has("runs")) root.CreateGroup("runs");
}

ResultsHeader ReadHeader(const h5::Group& root) {
  if (!root.HasAttribute("format") || root.StringAttribute("format") != kFormat) {
    throw BadInputError(root.file() + " is not an airpilot results file (no format attribute '" +
                        std::string(kFormat) + "')");
  }
  const int64_t version = root.IntAttribute("format_version");
  if (version != kResultsFormatVersion) {
    throw BadInputError(fmt::format("{}: results format version {}, this build reads {}",
                                    root.file(), version, kResultsFormatVersion));
  }
  ResultsHeader h;
  h.sweep_id = root.StringAttribute("sweep_id");
  h.sweep_name = root.StringAttribute("sweep_name");
  h.software_version = root.StringAttribute("software_version");
  h.git_commit = root.StringAttribute("git_commit");
  h.shard = root.StringAttribute("shard");
  h.runs_planned = root.IntAttribute("runs_planned");
  h.sweep_config_toml = root.ReadString("sweep_config_toml");
  return h;
}

void WriteTrajectory(h5::Group& parent, const std::string& name, const Trajectory& t) {
  h5::Group g = parent.CreateGroup(name);
  g.SetAttribute("controller", t.controller);
  const auto& s = t.samples;
  const hsize_t n = s.size();
  g.SetAttribute("samples", static_cast<int64_t>(n));
  g.WriteDoubles(
      "time", Rows(s, 1, [](const TrajectorySample& x) { return std::array<double, 1>{x.time_s}; }),
      {n}, "s", "simulation time after each agent step");
  g.WriteDoubles("position", Rows(s, 3, [](const TrajectorySample& x) { return x.position; }),
                 {n, 3}, "m", "true position, world ENU (x east, y north, z up)");
  g.WriteDoubles("velocity", Rows(s, 3, [](const TrajectorySample& x) { return x.velocity; }),
                 {n, 3}, "m/s", "true velocity, world ENU");
  g.WriteDoubles("attitude",
                 Rows(s, 4,
                      [](const TrajectorySample& x) {
                        return Eigen::Vector4d(x.attitude.w(), x.attitude.x(), x.attitude.y(),
                                               x.attitude.z());
                      }),
                 {n, 4}, "1", "unit quaternion (w, x, y, z), body FLU -> world ENU");
  g.WriteDoubles("target", Rows(s, 3, [](const TrajectorySample& x) { return x.target; }), {n, 3},
                 "m", "the leg's target, world ENU");
  g.WriteDoubles("gains", Rows(s, 3, [](const TrajectorySample& x) { return x.gains; }), {n, 3},
                 "1/s, 1/s^2, 1", "Kp, Ki, Kd in use (gains action mode)");
  g.WriteDoubles("motors", Rows(s, 4, [](const TrajectorySample& x) { return x.motors; }), {n, 4},
                 "1", "motor commands in [0, 1], PX4 order");
  g.WriteDoubles("wind", Rows(s, 3, [](const TrajectorySample& x) { return x.wind; }), {n, 3},
                 "m/s", "wind velocity at the drone (mean + gusts), world ENU");
  std::vector<double> path;
  for (const Eigen::Vector3d& p : t.planned_path) path.insert(path.end(), {p.x(), p.y(), p.z()});
  g.WriteDoubles("planned_path", path, {t.planned_path.size(), 3}, "m",
                 "waypoints of the planned path, world ENU (empty without a planner)");
}

Trajectory ReadTrajectory(const h5::Group& g) {
  Trajectory t;
  for (const char* name :
       {"time", "position", "velocity", "attitude", "target", "gains", "motors", "wind"}) {
    if (!g.Has(name)) {
      throw BadInputError(g.file() + ":" + g.path() + ": the trajectory has no '" + name +
                          "' dataset");
    }
  }
  t.controller = g.HasAttribute("controller") ? g.StringAttribute("controller") : "";
  const std::vector<double> time = g.ReadDoubles("time").values;
  const size_t n = time.size();
  const auto pos = CheckedRows(g, "position", n, 3), vel = CheckedRows(g, "velocity", n, 3),
             att = CheckedRows(g, "attitude", n, 4), tgt = CheckedRows(g, "target", n, 3),
             gains = CheckedRows(g, "gains", n, 3), mot = CheckedRows(g, "motors", n, 4),
             wind = CheckedRows(g, "wind", n, 3);
  t.samples.resize(n);
  for (size_t i = 0; i < n; ++i) {
    TrajectorySample& s = t.samples[i];
    s.time_s = time[i];
    s.position = Eigen::Vector3d(&pos[3 * i]);
    s.velocity = Eigen::Vector3d(&vel[3 * i]);
    s.attitude = Eigen::Quaterniond(att[4 * i], att[4 * i + 1], att[4 * i + 2], att[4 * i + 3]);
    s.target = Eigen::Vector3d(&tgt[3 * i]);
    s.gains = Eigen::Vector3d(&gains[3 * i]);
    s.motors = Eigen::Vector4d(&mot[4 * i]);
    s.wind = Eigen::Vector3d(&wind[3 * i]);
  }
  if (g.Has("planned_path")) {
    const h5::Array<double> p = g.ReadDoubles("planned_path");
    for (size_t i = 0; i + 2 < p.values.size(); i += 3) {
      t.planned_path.emplace_back(p.values[i], p.values[i + 1], p.values[i + 2]);
    }
  }
  return t;
}

RunStatus ReadRunStatus(const h5::Group& run_group) {
  return run_group.StringAttribute("status") == "complete" ? RunStatus::kComplete
                                                           : RunStatus::kFailed;
}

void WriteRunStatus(h5::Group& run_group, RunStatus status) {
  run_group.SetAttribute("status",
                         std::string(status == RunStatus::kComplete ? "complete" : "failed"));
}

void WriteRun(h5::Group& root, const RunRecord& r) {
  h5::Group runs = root.Has("runs") ? root.OpenGroup("runs") : root.CreateGroup("runs");
  if (runs.Has(r.id)) runs.Remove(r.id);
  h5::Group g = runs.CreateGroup(r.id);
  g.SetAttribute("id", r.id);
  g.SetAttribute("index", r.index);
  WriteRunStatus(g, r.status);
  g.SetAttribute("error", r.error);
  g.SetAttribute("controller", r.controller);
  g.SetAttribute("seed", r.seed);
  g.SetAttribute("wall_s", r.wall_s);
  g.WriteString("config_toml", r.config_toml, "the run's fully resolved config (TOML)");
  if (!r.inputs.empty()) {
    g.WriteString("inputs", r.inputs,
                  "the files the run read besides its config: one 'HASH NAME' line each");
  }
  h5::Group axes = g.CreateGroup("axes");
  for (const auto& [key, value] : r.axes) axes.SetAttribute(key, value);
  if (r.status != RunStatus::kComplete) return;
  h5::Group eval = g.CreateGroup("evaluation");
  h5::Group summary = eval.CreateGroup("summary");
  WriteSummaryAttributes(summary, r.evaluation.summary);
  {
    TableWriter t(eval, "legs", r.evaluation.legs.size(), "every evaluation leg (one per episode)");
    t.Fields(LegFields(), r.evaluation.legs, &Self<LegMetrics>);
    t.Finish();
  }
  eval.WriteDoubles("returns", r.evaluation.returns, {r.evaluation.returns.size()}, "",
                    "return of each evaluation episode under the run's reward");
  if (r.training) WriteTraining(g, *r.training);
  h5::Group flights = g.CreateGroup("trajectories");
  for (size_t i = 0; i < r.trajectories.size(); ++i) {
    const int leg = i < r.trajectory_legs.size() ? r.trajectory_legs[i] : static_cast<int>(i);
    WriteTrajectory(flights, fmt::format("leg_{}", leg), r.trajectories[i]);
  }
}

RunRecord ReadRun(const h5::Group& g, bool with_data) {
  RunRecord r;
  r.id = g.StringAttribute("id");
  r.index = g.IntAttribute("index");
  r.status = ReadRunStatus(g);
  r.error = g.StringAttribute("error");
  r.controller = g.StringAttribute("controller");
  r.seed = g.IntAttribute("seed");
  r.wall_s = g.DoubleAttribute("wall_s");
  r.config_toml = g.ReadString("config_toml");
  if (g.Has("inputs")) r.inputs = g.ReadString("inputs");
  const h5::Group axes = g.OpenGroup("axes");
  for (const std::string& key : axes.AttributeNames()) r.axes[key] = axes.StringAttribute(key);
  if (r.status != RunStatus::kComplete) return r;
  const h5::Group eval = g.OpenGroup("evaluation");
  r.evaluation.summary = ReadSummaryAttributes(eval.OpenGroup("summary"));
  if (!with_data) return r;
  ReadFields(eval.OpenGroup("legs"), LegFields(), r.evaluation.legs, &MutableSelf<LegMetrics>);
  r.evaluation.returns = eval.ReadDoubles("returns").values;
  if (g.Has("training")) r.training = ReadTraining(g);
  const h5::Group flights = g.OpenGroup("trajectories");
  for (const std::string& name : flights.Children()) {
    r.trajectories.push_back(ReadTrajectory(flights.OpenGroup(name)));
    r.trajectory_legs.push_back(LegOfFlight(flights, name));
  }
  return r;
}

std::vector<std::string> RunIds(const h5::Group& root) {
  if (!root.Has("runs")) return {};
  const h5::Group runs = root.OpenGroup("runs");
  std::vector<std::pair<int64_t, std::string>> order;
  for (const std::string& id : runs.Children()) {
    order.emplace_back(runs.OpenGroup(id).IntAttribute("index"), id);
  }
  std::sort(order.begin(), order.end());
  std::vector<std::string> ids;
  for (auto& [index, id] : order) ids.push_back(id);
  return ids;
}

void WriteResultsFileAtomically(const std::string& path, const ResultsHeader& header,
                                const std::vector<RunRecord>& runs,
                                const std::function<void(h5::Group& root)>& extra) {
  h5::File f = h5::File::Create(path);
  h5::Group root = f.root();
  WriteHeader(root, header);
  for (const RunRecord& r : runs) WriteRun(root, r);
  if (extra) extra(root);
  root = h5::Group(h5::Handle(), "", "");
  f.Commit();
}

ResultsHeader SingleRunHeader(const std::string& sweep_id, const std::string& name,
                              const std::string& config_toml) {
  ResultsHeader header;
  header.sweep_id = sweep_id;
  header.sweep_name = name;
  header.sweep_config_toml = config_toml;
  header.software_version = SoftwareVersion();
  header.git_commit = GitCommit();
  header.runs_planned = 1;
  return header;
}

void CheckNewOutputFile(const std::string& path) {
  namespace fs = std::filesystem;
  if (fs::exists(path))
    throw BadInputError(path + " exists (nothing was overwritten); choose another name");
  const fs::path folder = fs::absolute(path).parent_path();
  if (!fs::is_directory(folder)) throw BadInputError(path + ": no such folder " + folder.string());
  if (access(folder.c_str(), W_OK) != 0)
    throw BadInputError(path + ": folder " + folder.string() + " is not writable");
}

}  // namespace airpilot
