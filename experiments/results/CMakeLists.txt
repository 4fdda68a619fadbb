# The results file (schema, writer, reader), the report and its statistics, the JSON outputs.
airpilot_library(airpilot_results
  SOURCES evaluation_json.cc metrics_doc.cc metrics_report.cc record_fields.cc report.cc
      results_file.cc statistics.cc
  HEADERS evaluation_json.h json_writer.h metrics_doc.h metrics_report.h record_fields.h report.h
      results_file.h statistics.h table_writer.h
  DEPS airpilot_run airpilot_hdf5 fmt::fmt nlohmann_json::nlohmann_json)
