#include "agents/ppo/ppo_checkpoint.h"

#include <algorithm>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace airpilot::agents::ppo_checkpoint {
namespace {

constexpr char kMagic[9] = "AIRPPOCK";
constexpr uint32_t kVersion = 2;  // 2: the random state member by member (BinaryWriter::Field)

void WriteArchitecture(BinaryWriter& w, const Architecture& a) {
  w.Tag("ARCH");
  w.Scalar(a.observation_size);
  w.Scalar(a.action_size);
  w.Scalar(a.num_envs);
  w.Scalar(a.hidden_size);
  w.Scalar(a.hidden_layers);
  w.Scalar(a.shared_trunk);
  w.Scalar(a.normalize_observations);
  w.Scalar(a.parameter_count);
}

Architecture ReadArchitecture(BinaryReader& r) {
  r.Tag("ARCH");
  Architecture a;
  a.observation_size = r.Scalar<int32_t>("architecture");
  a.action_size = r.Scalar<int32_t>("architecture");
  a.num_envs = r.Scalar<int32_t>("architecture");
  a.hidden_size = r.Scalar<int32_t>("architecture");
  a.hidden_layers = r.Scalar<int32_t>("architecture");
  a.shared_trunk = r.Scalar<uint8_t>("architecture");
  a.normalize_observations = r.Scalar<uint8_t>("architecture");
  a.parameter_count = r.Scalar<int64_t>("architecture");
  return a;
}

// Hyperparameters by name (walking Describe), so the format follows PpoParams without a
// hand-kept field list.
void WriteParams(BinaryWriter& w, const PpoParams& params) {
  w.Tag("PARM");
  PpoParams copy = params;
  ParamList list;
  copy.Describe(list);
  w.Scalar<int32_t>(static_cast<int32_t>(list.params().size()));
  for (const Param& p : list.params()) {
    w.Scalar<uint8_t>(static_cast<uint8_t>(p.kind));
    w.Scalar<uint16_t>(static_cast<uint16_t>(p.name.size()));
    w.Bytes(p.name.data(), p.name.size());
    switch (p.kind) {
      case ParamKind::kDouble:
        w.Scalar(*static_cast<const double*>(p.ptr));
        break;
      case ParamKind::kInt:
        w.Scalar<int32_t>(*static_cast<const int*>(p.ptr));
        break;
      case ParamKind::kBool:
        w.Scalar<uint8_t>(*static_cast<const bool*>(p.ptr));
        break;
      case ParamKind::kVec3:
        for (double v : *static_cast<const Vec3Param*>(p.ptr)) w.Scalar(v);
        break;
      default:
        throw std::logic_error("PpoParams has a field kind the checkpoint cannot store");
    }
  }
}

PpoParams ReadParams(BinaryReader& r) {
  r.Tag("PARM");
  PpoParams params;
  ParamList list;
  params.Describe(list);
  const int32_t count = r.Scalar<int32_t>("hyperparameters");
  if (count < 0 || count > 1000) throw std::runtime_error("checkpoint corrupt: hyperparameters");
  for (int32_t k = 0; k < count; ++k) {
    const auto kind = static_cast<ParamKind>(r.Scalar<uint8_t>("hyperparameters"));
    std::string name(r.Scalar<uint16_t>("hyperparameters"), '\0');
    r.Bytes(name.data(), name.size(), "hyperparameters");
    const auto it = std::find_if(list.params().begin(), list.params().end(),
                                 [&](const Param& p) { return p.name == name; });
    if (it == list.params().end() || it->kind != kind) {
      throw std::runtime_error("checkpoint holds an unknown hyperparameter \"" + name + "\"");
    }
    switch (kind) {
      case ParamKind::kDouble:
        *static_cast<double*>(it->ptr) = r.Scalar<double>("hyperparameters");
        break;
      case ParamKind::kInt:
        *static_cast<int*>(it->ptr) = r.Scalar<int32_t>("hyperparameters");
        break;
      case ParamKind::kBool:
        *static_cast<bool*>(it->ptr) = r.Scalar<uint8_t>("hyperparameters") != 0;
        break;
      case ParamKind::kVec3:
        for (double& v : *static_cast<Vec3Param*>(it->ptr)) v = r.Scalar<double>("hyperparameters");
        break;
      default:
        throw std::runtime_error("checkpoint corrupt: hyperparameter kind");
    }
  }
  return params;
}

void WriteRng(BinaryWriter& w, const Rng& rng) { w.Field(rng); }

void ReadRng(BinaryReader& r, Rng& rng) { r.Field(rng, "random state"); }

}  // namespace

std::string Architecture::ToString() const {
  std::ostringstream s;
  s << "obs " << observation_size << ", act " << action_size << ", " << num_envs << " envs, "
    << hidden_layers << " x " << hidden_size << " tanh, "
    << (shared_trunk ? "shared trunk" : "separate networks")
    << (normalize_observations ? ", normalised observations" : "") << ", " << parameter_count
    << " parameters";
  return s.str();
}

Architecture ArchitectureOf(const ActorCriticLayout& layout, int num_envs,
                            const PpoParams& params) {
  Architecture a;
  a.observation_size = layout.shape.observation_size;
  a.action_size = layout.shape.action_size;
  a.num_envs = num_envs;
  a.hidden_size = layout.shape.hidden_size;
  a.hidden_layers = layout.shape.hidden_layers;
  a.shared_trunk = layout.shape.shared_trunk;
  a.normalize_observations = params.normalize_observations;
  a.parameter_count = layout.parameter_count;
  return a;
}

void WriteHeader(BinaryWriter& w, const Architecture& architecture, const PpoParams& params) {
  w.Bytes(kMagic, 8);
  w.Scalar<uint32_t>(kVersion);
  WriteArchitecture(w, architecture);
  WriteParams(w, params);
}

Header ReadHeader(BinaryReader& r) {
  char magic[8];
  r.Bytes(magic, 8, "the file magic");
  if (std::memcmp(magic, kMagic, 8) != 0) {
    throw std::runtime_error("not a PPO checkpoint (bad magic)");
  }
  const uint32_t version = r.Scalar<uint32_t>("the format version");
  if (version != kVersion) {
    throw std::runtime_error("unsupported PPO checkpoint version " + std::to_string(version) +
                             " (this build reads version " + std::to_string(kVersion) + ")");
  }
  Header h;
  h.architecture = ReadArchitecture(r);
  h.params = ReadParams(r);
  return h;
}

void WriteState(BinaryWriter& w, const PpoState& s) {
  w.Tag("NETW");
  w.Vector(s.parameters);
  w.Tag("ADAM");
  w.Scalar<int64_t>(s.adam.step);
  w.Vector(s.adam.m);
  w.Vector(s.adam.v);
  w.Tag("NORM");
  w.Vector(s.observation_rms.mean);
  w.Vector(s.observation_rms.var);
  w.Scalar(s.observation_rms.count);
  w.Tag("RNGS");
  WriteRng(w, s.rollout_rng);
  WriteRng(w, s.shuffle_rng);
  WriteRng(w, s.act_rng);
  w.Tag("PROG");
  w.Scalar<int64_t>(s.timesteps);
  w.Scalar<int64_t>(s.iterations);
  w.Scalar<int64_t>(s.episodes);
  w.Scalar<uint8_t>(s.env_started);
  const auto envs = static_cast<Eigen::Index>(s.running_episodes.size());
  Eigen::VectorXd returns(envs);
  Eigen::Matrix<int64_t, Eigen::Dynamic, 1> lengths(envs);
  for (Eigen::Index i = 0; i < envs; ++i) {
    returns(i) = s.running_episodes[i].episode_return;
    lengths(i) = s.running_episodes[i].length;
  }
  w.Vector(returns);
  w.Vector(lengths);
  w.Vector(s.recent_returns);
  w.Vector(s.recent_lengths);
  w.Scalar<int64_t>(s.recent_count);
  w.Tag("END!");
}

// Reads into `s`, whose vectors are already sized by the trainer's architecture.
void ReadState(BinaryReader& r, PpoState& s) {
  const Eigen::Index p = s.parameters.size();
  const Eigen::Index obs = s.observation_rms.mean.size();
  const auto envs = static_cast<Eigen::Index>(s.running_episodes.size());
  r.Tag("NETW");
  r.Vector(s.parameters, p, "network parameters");
  r.Tag("ADAM");
  s.adam.step = r.Scalar<int64_t>("Adam step");
  r.Vector(s.adam.m, p, "Adam first moments");
  r.Vector(s.adam.v, p, "Adam second moments");
  r.Tag("NORM");
  r.Vector(s.observation_rms.mean, obs, "observation mean");
  r.Vector(s.observation_rms.var, obs, "observation variance");
  s.observation_rms.count = r.Scalar<double>("observation count");
  r.Tag("RNGS");
  ReadRng(r, s.rollout_rng);
  ReadRng(r, s.shuffle_rng);
  ReadRng(r, s.act_rng);
  r.Tag("PROG");
  s.timesteps = r.Scalar<int64_t>("progress");
  s.iterations = r.Scalar<int64_t>("progress");
  s.episodes = r.Scalar<int64_t>("progress");
  s.env_started = r.Scalar<uint8_t>("progress") != 0;
  Eigen::VectorXd returns;
  Eigen::Matrix<int64_t, Eigen::Dynamic, 1> lengths;
  r.Vector(returns, envs, "episode returns");
  r.Vector(lengths, envs, "episode lengths");
  for (Eigen::Index i = 0; i < envs; ++i) s.running_episodes[i] = {returns(i), lengths(i)};
  r.Vector(s.recent_returns, kEpisodeWindow, "recent episode returns");
  r.Vector(s.recent_lengths, kEpisodeWindow, "recent episode lengths");
  s.recent_count = r.Scalar<int64_t>("progress");
  r.Tag("END!");
  const std::string bad = NonFinitePart(s);
  if (!bad.empty()) {
    throw std::runtime_error("checkpoint holds non-finite " + bad +
                             " (NaN or infinity): a diverged or damaged policy");
  }
}

}  // namespace airpilot::agents::ppo_checkpoint
