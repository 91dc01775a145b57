#include "tentacle/io/run_writer.hpp"

#include <fmt/compile.h>
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <ostream>
#include <stdexcept>
#include <string_view>

#include "tentacle/io/checked_file.hpp"
#include "tentacle/io/output_directory.hpp"
#include "tentacle/io/run_summary.hpp"
#include "tentacle/io/scenario_yaml.hpp"
#include "tentacle/sim/monitor.hpp"
#include "tentacle/sim/record_schedule.hpp"
#include "tentacle/sim/run.hpp"

namespace tentacle {

namespace {

namespace fs = std::filesystem;

// shortest round-trip form (fmt's "{}", the same bytes), format string compiled
inline void put_number(fmt::memory_buffer& buf, double x) { fmt::format_to(std::back_inserter(buf), FMT_COMPILE("{}"), x); }
// the same into a char array with room for it (a double takes at most 24 characters)
inline char* put_number(char* p, double x) { return fmt::format_to(p, FMT_COMPILE("{}"), x); }
constexpr std::size_t kMaxNumberChars = 32;

}  // namespace

struct RunDirectoryWriter::Impl {
  Impl(const ScenarioSpec& s, fs::path d, std::chrono::steady_clock::time_point t0, std::string disp)
      : spec(s), dir(std::move(d)), display(disp.empty() ? dir.string() : std::move(disp)), started(t0) {}
  const ScenarioSpec& spec;
  fs::path dir;
  std::string display;  // DIR as the messages name it
  std::chrono::steady_clock::time_point started;
  std::unique_ptr<Monitor> monitor;
  std::unique_ptr<CheckedFile> ts, shapes;
  [[nodiscard]] std::unique_ptr<CheckedFile> open(const char* name) const {
    return std::make_unique<CheckedFile>(dir / name, (fs::path(display) / name).string());
  }
  fmt::memory_buffer buf;
  std::vector<char> line;  // one timeseries row
  RecordSchedule schedule;
  std::vector<double> row, last_row;
  std::vector<char> present, last_present;
  Eigen::Matrix<double, Eigen::Dynamic, 8> shape;
  std::string summary;  // summary.json as written

  void record(const Model& model, const Data& data, long long k) {
    if (schedule.row_due(k)) {
      monitor->evaluate(model, data, row, present);
      last_row = row;  // same sizes after the first row: no allocation
      last_present = present;
      if (ts) {
        line.resize(row.size() * (kMaxNumberChars + 1) + 1);  // sized once
        char* p = line.data();
        for (std::size_t i = 0; i < row.size(); ++i) {
          if (i) *p++ = ',';
          if (present[i]) p = put_number(p, row[i] + 0.0);  // + 0.0: no "-0"
        }
        *p++ = '\n';
        ts->write(std::string_view(line.data(), static_cast<std::size_t>(p - line.data())));
      }
    }
    if (schedule.snapshot_due(k)) {
      monitor->shape(model, data, shape);
      buf.clear();
      for (int i = 0; i < shape.rows(); ++i) {
        put_number(buf, data.t);
        for (int c = 0; c < 8; ++c) {
          buf.push_back(',');
          put_number(buf, shape(i, c));
        }
        buf.push_back('\n');
      }
      shapes->write(buf);
    }
  }
};

RunDirectoryWriter::RunDirectoryWriter(const ScenarioSpec& spec, fs::path dir, std::chrono::steady_clock::time_point started,
                                       std::string display)
    : impl_(std::make_unique<Impl>(spec, std::move(dir), started, std::move(display))) {}

RunDirectoryWriter::~RunDirectoryWriter() = default;

void RunDirectoryWriter::on_start(const Model& model, const Data& data) {
  Impl& w = *impl_;
  w.monitor = std::make_unique<Monitor>(model);
  if (w.spec.output.timeseries) w.ts = w.open("timeseries.csv");
  w.shapes = w.open("shapes.csv");
  // headers
  const auto& names = w.monitor->names();
  if (w.ts) {
    w.buf.clear();
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (i) w.buf.push_back(',');
      w.buf.append(std::string_view(names[i]));
    }
    w.buf.push_back('\n');
    w.ts->write(w.buf);
  }
  w.shapes->write(std::string_view("t,s,theta,q,x,y,z,kappa_theta,kappa_q\n"));

  // sampling and snapshot step indices (sim/record_schedule.hpp)
  w.schedule = RecordSchedule(w.spec, model);
  w.record(model, data, data.step);
}

void RunDirectoryWriter::on_step(const Model& model, const Data& data) { impl_->record(model, data, data.step); }

void RunDirectoryWriter::on_finish(const Model& model, const Data& data, const RunSummary& s) {
  Impl& w = *impl_;
  const ScenarioSpec& spec = w.spec;
  if (w.ts) w.ts->close();
  w.shapes->close();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w.started).count();

  // summary.json: the final state, or after a numerical failure the last recorded (valid) one
  std::vector<double>& row = w.row;
  std::vector<char>& present = w.present;
  if (summary_reads_final_state(data.status))
    w.monitor->evaluate(model, data, row, present);
  else {
    row = w.last_row;
    present = w.last_present;
  }
  w.summary = run_summary_json(spec, model, data, s, w.monitor->names(), row, present, wall);
  write_file_checked(w.dir / "summary.json", w.summary, (fs::path(w.display) / "summary.json").string());
}

const std::string& RunDirectoryWriter::summary_json() const { return impl_->summary; }

void write_resolved(const ScenarioSpec& spec, const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw OutputError("cannot create output directory " + dir.string() + ": " + ec.message());
  write_file_checked(dir / "resolved.yaml", to_yaml(spec));
}

RunOutcome run_to_directory(const ScenarioSpec& spec, const RunOptions& opts, std::ostream& log) {
  const auto wall0 = std::chrono::steady_clock::now();
  std::shared_ptr<const Model> compiled = opts.model;
  if (!compiled) compiled = std::make_shared<const Model>(compile(spec));  // throws InputError
  const Model& model = *compiled;
  OutputDirectory dir(opts.out_dir, opts.force);  // lock, refuse-or-force, staging (io/output_directory.hpp)
  write_file_checked(dir.staging() / "resolved.yaml", to_yaml(spec), (fs::path(dir.display()) / "resolved.yaml").string());
  // make_data(model) names a phase of kind external that has no controller (InputError, exit 2)
  Data data = opts.external.empty() ? make_data(model) : make_data(model, opts.external);
  if (opts.command_source != nullptr) attach_command_source(data, opts.command_source, opts.command_period_steps);
  RunDirectoryWriter writer(spec, dir.staging(), wall0, dir.display());
  std::vector<RunObserver*> observers{&writer};
  observers.insert(observers.end(), opts.observers.begin(), opts.observers.end());
  RunControl control;
  control.stop = opts.stop;
  control.perturbation = opts.perturbation;
  bool printed = false;
  if (opts.progress)
    control.progress = [&](double t, double t_end) {
      log << fmt::format("\rtentacle: t = {:.3f} / {:.3f} s ({:.0f}%)", t, t_end, 100.0 * t / t_end) << std::flush;
      printed = true;
    };
  const RunSummary s = run(model, data, observers, control);
  if (printed) log << "\n";
  dir.publish();  // the whole run appears at once as opts.out_dir

  RunOutcome out;
  out.status = s.status;
  out.t_end = s.t_end;
  out.steps = s.steps;
  out.message = s.message;
  out.exit_code = s.finished() ? 0 : 1;
  for (int k = 0; k < kWarningKinds; ++k)
    if (s.warnings.stat[static_cast<std::size_t>(k)].count > 0)
      out.warnings.push_back(warning_message(static_cast<WarningKind>(k), s.warnings.stat[static_cast<std::size_t>(k)]));
  out.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  out.summary = s;
  out.summary_json = writer.summary_json();
  return out;
}

}  // namespace tentacle
