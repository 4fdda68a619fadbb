#include "experiments/results/evaluation_json.h"

#include "experiments/results/json_writer.h"
#include "experiments/results/metrics_report.h"
#include "experiments/results/record_fields.h"

namespace airpilot {

std::string EvaluationJson(const EvaluationReport& report) {
  const EvaluationResult& r = report.result;
  JsonWriter j;
  j.BeginObject()
      .Value("controller", report.controller)
      .Value("episodes", report.episodes)
      .Value("seed", static_cast<long>(report.seed))
      .Value("wind_mps", report.wind_mps);
  WriteFields(j, SummaryFields(), r.summary);
  j.Value("wall_s", report.wall_s).BeginObject("gain_schedule");
  for (const char* key : {"time_s", "pe_m", "kp", "ki", "kd"}) {
    j.BeginArray(key);
    for (const GainSample& g : report.schedule) {
      const std::string k = key;
      j.Value(nullptr, k == "time_s" ? g.time_s
                       : k == "pe_m" ? g.pe_m
                       : k == "kp"   ? g.kp
                       : k == "ki"   ? g.ki
                                     : g.kd);
    }
    j.EndArray();
  }
  j.EndObject().BeginArray("per_leg");
  for (const LegMetrics& leg : r.legs) {
    j.BeginObject();
    WriteFields(j, LegFields(), leg);
    j.EndObject();
  }
  j.EndArray().EndObject();
  return j.str();
}

}  // namespace airpilot
