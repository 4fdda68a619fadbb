// RunRenderParams: the [render] table of a run config: how videos look (envs/render's
// RenderParams) and how many of the run's stored evaluation flights are rendered when it ends.
#pragma once

#include <vector>

#include "envs/render/render_params.h"

namespace airpilot {

struct RunRenderParams {
  render::RenderParams video;
  int videos = 0;  // the first `videos` stored flights (evaluation.trajectories) become MP4s

  void Describe(ParamList& p) {
    video.Describe(p);
    p.Add("videos", videos, "", 0, 1e6,
          "at the end of a run, render its first `videos` stored evaluation flights to MP4 in "
          "the folder beside the results file (<results>.videos/<run id>_leg<k>.mp4)");
  }
  std::vector<ParamError> Validate(int stored_trajectories) const {
    std::vector<ParamError> errors = video.Validate();
    if (videos > stored_trajectories) {
      errors.push_back({"videos",
                        "renders stored flights: at most evaluation.trajectories",
                        {"evaluation.trajectories", "evaluation.episodes"}});
    }
    return errors;
  }
};

}  // namespace airpilot
