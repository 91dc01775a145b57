#include "tentacle/sweep/results_table.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>

#include "tentacle/io/checked_file.hpp"
#include "tentacle/io/output_error.hpp"
#include "tentacle/io/scenario_yaml.hpp"

namespace tentacle::sweep {

namespace fs = std::filesystem;
using nlohmann::json;

// ---- CSV ------------------------------------------------------------------------------------------------

std::string csv_line(const std::vector<std::string>& cells) {
  std::string out;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (i) out += ',';
    const std::string& c = cells[i];
    if (c.find_first_of(",\"\r\n") == std::string::npos) {
      out += c;
      continue;
    }
    out += '"';
    for (const char ch : c) {
      if (ch == '"') out += '"';
      out += ch;
    }
    out += '"';
  }
  out += '\n';
  return out;
}

bool parse_csv_line(std::string_view line, std::vector<std::string>& cells) {
  cells.clear();
  if (!line.empty() && line.back() == '\n') line.remove_suffix(1);
  std::string cell;
  std::size_t i = 0;
  for (;;) {
    cell.clear();
    if (i < line.size() && line[i] == '"') {
      ++i;
      for (;;) {
        if (i >= line.size()) return false;  // an open quote
        if (line[i] == '"') {
          if (i + 1 < line.size() && line[i + 1] == '"') {
            cell += '"';
            i += 2;
            continue;
          }
          ++i;
          break;
        }
        cell += line[i++];
      }
      if (i < line.size() && line[i] != ',') return false;  // text after a closing quote
    } else {
      while (i < line.size() && line[i] != ',') {
        if (line[i] == '"') return false;
        cell += line[i++];
      }
    }
    cells.push_back(cell);
    if (i >= line.size()) return true;
    ++i;  // the comma
  }
}

namespace {

/// The records of CSV text: each ends at an LF outside quotes (included). `complete` receives the length of
/// the whole records; what follows (a torn record) is left out.
std::vector<std::string_view> csv_records(std::string_view text, std::size_t& complete) {
  std::vector<std::string_view> out;
  bool quoted = false;
  std::size_t begin = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '"') quoted = !quoted;  // a doubled quote toggles twice
    else if (c == '\n' && !quoted) {
      out.push_back(text.substr(begin, i + 1 - begin));
      begin = i + 1;
    }
  }
  complete = begin;
  return out;
}

bool parse_size(std::string_view s, std::size_t& out) {
  if (s.empty()) return false;
  const auto* end = s.data() + s.size();
  const auto r = std::from_chars(s.data(), end, out);
  return r.ec == std::errc() && r.ptr == end;
}

std::string read_all(const fs::path& p, bool& ok) {
  ok = false;
  std::string text;
  const int fd = ::open(p.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return text;
  char buf[65536];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0) {
      if (errno == EINTR) continue;
      ::close(fd);
      return text;
    }
    if (n == 0) break;
    text.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fd);
  ok = true;
  return text;
}

std::string read_fd(int fd) {
  std::string text;
  char buf[65536];
  ::lseek(fd, 0, SEEK_SET);
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw OutputError(std::string("cannot read a journal: ") + std::strerror(errno));
    }
    if (n == 0) break;
    text.append(buf, static_cast<std::size_t>(n));
  }
  return text;
}

/// Writes `bytes` to `path` through a temporary file beside it and a rename (readers see the old file or the
/// whole new one).
void write_atomically(const fs::path& path, std::string_view bytes) {
  const fs::path tmp = path.parent_path() / ("." + path.filename().string() + ".tmp-" + std::to_string(::getpid()));
  write_file_checked(tmp, bytes, path.string());
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    std::error_code ec;
    fs::remove(tmp, ec);
    throw OutputError("cannot write " + path.string() + ": " + std::strerror(err));
  }
}

void write_whole(int fd, std::string_view bytes, const std::string& display) {
  // one write(): with O_APPEND the line lands whole at the end (a kill leaves at most a torn last line)
  const ssize_t n = ::write(fd, bytes.data(), bytes.size());
  if (n < 0 || static_cast<std::size_t>(n) != bytes.size())
    throw OutputError("cannot write " + display + ": " + (n < 0 ? std::strerror(errno) : "short write"));
}

std::string journal_first_line(const std::string& fingerprint, Shard shard) {
  return "# tentacle sweep " + fingerprint + " shard " + std::to_string(shard.index) + "/" +
         std::to_string(shard.count) + "\n";
}

int status_column(const std::vector<std::string>& header) {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == "status") return static_cast<int>(i);
  return -1;
}

/// The entries a sweep directory may hold (sweep.yaml, base.yaml, manifest.json, shards/, runs/, results.csv and
/// the temporary files of their atomic writes).
bool sweep_entry(const std::string& name) {
  static const std::set<std::string> names{"sweep.yaml", "base.yaml", "manifest.json", "shards", "runs", "results.csv"};
  return names.count(name) > 0 || (!name.empty() && name[0] == '.' && name.find(".tmp-") != std::string::npos);
}

std::string manifest_text(const SweepPlan& plan) {
  json j;
  j["fingerprint"] = plan.fingerprint;
  j["name"] = plan.spec.name;
  j["n_tasks"] = plan.n_tasks;
  j["columns"] = plan.header();
  return j.dump(2) + "\n";
}

struct Manifest {
  bool present = false, readable = false;
  std::string fingerprint, name;
  std::size_t n_tasks = 0;
  std::vector<std::string> columns;
};

Manifest read_manifest(const fs::path& dir) {
  Manifest m;
  const fs::path p = dir / "manifest.json";
  std::error_code ec;
  if (!fs::exists(p, ec)) return m;
  m.present = true;
  bool ok = false;
  const std::string text = read_all(p, ok);
  if (!ok) return m;
  try {
    const json j = json::parse(text);
    m.fingerprint = j.at("fingerprint").get<std::string>();
    m.name = j.at("name").get<std::string>();
    m.n_tasks = j.at("n_tasks").get<std::size_t>();
    m.columns = j.at("columns").get<std::vector<std::string>>();
    m.readable = true;
  } catch (const std::exception&) {
    m.readable = false;
  }
  return m;
}

}  // namespace

// ---- shards ---------------------------------------------------------------------------------------------

bool parse_shard(std::string_view text, Shard& out) {
  const auto slash = text.find('/');
  if (slash == std::string_view::npos) return false;
  Shard s;
  if (!parse_size(text.substr(0, slash), s.index) || !parse_size(text.substr(slash + 1), s.count)) return false;
  if (s.count < 1 || s.index >= s.count) return false;
  out = s;
  return true;
}

bool shard_from_environment(Shard& out, std::string* which) {
  auto get = [](const char* name, std::size_t& v) {
    const char* s = std::getenv(name);
    return s != nullptr && parse_size(s, v);
  };
  std::size_t id = 0, count = 0, min = 0;
  if (get("SLURM_ARRAY_TASK_ID", id) && get("SLURM_ARRAY_TASK_COUNT", count)) {
    if (!get("SLURM_ARRAY_TASK_MIN", min)) min = 0;
    if (id >= min && id - min < count) {
      out = {id - min, count};
      if (which) *which = "SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN of SLURM_ARRAY_TASK_COUNT";
      return true;
    }
  }
  if (get("OMPI_COMM_WORLD_RANK", id) && get("OMPI_COMM_WORLD_SIZE", count) && id < count) {
    out = {id, count};
    if (which) *which = "OMPI_COMM_WORLD_RANK of OMPI_COMM_WORLD_SIZE";
    return true;
  }
  if (get("PMI_RANK", id) && get("PMI_SIZE", count) && id < count) {
    out = {id, count};
    if (which) *which = "PMI_RANK of PMI_SIZE";
    return true;
  }
  return false;
}

std::vector<std::size_t> shard_tasks(std::size_t n_tasks, Shard shard) {
  std::vector<std::size_t> out;
  if (shard.count == 0) return out;
  for (std::size_t i = shard.index; i < n_tasks; i += shard.count) out.push_back(i);
  return out;
}

std::string shard_name(Shard shard) {
  return "shard-" + std::to_string(shard.index) + "-of-" + std::to_string(shard.count);
}

// ---- the directory --------------------------------------------------------------------------------------

void prepare_directory(const std::string& dir, const SweepPlan& plan) {
  const fs::path d(dir);
  std::error_code ec;
  if (fs::exists(d, ec) && !fs::is_directory(d, ec)) {
    Diagnostics diags;
    diags.add(dir, "", "is a file, not a sweep directory");
    throw InputError(diags);
  }
  const Manifest m = read_manifest(d);
  if (m.present) {
    if (!m.readable || m.fingerprint != plan.fingerprint) {
      Diagnostics diags;
      diags.add(dir, "",
                "holds the results of another sweep (fingerprint " + (m.readable ? m.fingerprint : "unreadable") +
                    ", this one " + plan.fingerprint + "): a changed sweep file or base scenario needs another --out");
      throw InputError(diags);
    }
  } else if (fs::is_directory(d, ec)) {
    std::vector<std::string> others;
    for (const auto& e : fs::directory_iterator(d, ec))
      if (!sweep_entry(e.path().filename().string())) others.push_back(e.path().filename().string());
    if (!others.empty()) {
      Diagnostics diags;
      diags.add(dir, "", "is not a sweep directory (it holds " + others.front() +
                             (others.size() > 1 ? " and " + std::to_string(others.size() - 1) + " more" : "") +
                             "): choose another --out");
      throw InputError(diags);
    }
  }
  fs::create_directories(d / "shards", ec);
  if (ec) throw OutputError("cannot create " + (d / "shards").string() + ": " + ec.message());
  if (m.present) return;
  // the manifest last: it marks the directory complete (concurrent shards write the same bytes, each atomically)
  write_atomically(d / "sweep.yaml", plan.sweep_text);
  write_atomically(d / "base.yaml", to_yaml(plan.base_spec));
  write_atomically(d / "manifest.json", manifest_text(plan));
}

// ---- the journal ----------------------------------------------------------------------------------------

Journal::Journal(const std::string& dir, const SweepPlan& plan, Shard shard) {
  const fs::path shards = fs::path(dir) / "shards";
  const fs::path path = shards / (shard_name(shard) + ".csv");
  const fs::path timing = shards / ("timing-" + std::to_string(shard.index) + "-of-" + std::to_string(shard.count) + ".csv");
  const std::string display = path.string();
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) throw OutputError("cannot open " + display + ": " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd_);
    fd_ = -1;
    Diagnostics diags;
    diags.add(display, "", "another tentacle sweep is running this shard");
    throw InputError(diags);
  }
  try {
    const std::string first = journal_first_line(plan.fingerprint, shard);
    const std::vector<std::string> header = plan.header();
    const std::string header_line = csv_line(header);
    const std::string text = read_fd(fd_);
    std::size_t complete = 0;
    const auto records = csv_records(text, complete);
    if (records.size() < 2) {
      // new, or killed before its header was whole: start it again
      if (::ftruncate(fd_, 0) != 0) throw OutputError("cannot write " + display + ": " + std::strerror(errno));
      write_whole(fd_, first + header_line, display);
    } else {
      Diagnostics diags;
      if (records[0] != first)
        diags.add(display, "", "its first line is '" + std::string(records[0].substr(0, records[0].size() - 1)) +
                                   "', not '" + first.substr(0, first.size() - 1) + "' (another sweep or shard)");
      else if (records[1] != header_line)
        diags.add(display, "", "its header differs from this sweep's columns");
      if (!diags.ok()) throw InputError(diags);
      const int status_col = status_column(header);
      std::vector<std::string> cells;
      for (std::size_t r = 2; r < records.size(); ++r) {
        std::size_t task = 0;
        if (!parse_csv_line(records[r], cells) || cells.size() != header.size() || !parse_size(cells[0], task) ||
            task >= plan.n_tasks || task % shard.count != shard.index) {
          diags.add(display, "", "line " + std::to_string(r + 1) + " is malformed");
          break;
        }
        done_[task] = status_col >= 0 ? cells[static_cast<std::size_t>(status_col)] : std::string();
      }
      if (!diags.ok()) throw InputError(diags);
      // a torn last line (a kill in the middle of a write): dropped, so that the next line starts whole
      if (complete < text.size() && ::ftruncate(fd_, static_cast<off_t>(complete)) != 0)
        throw OutputError("cannot write " + display + ": " + std::strerror(errno));
    }
    timing_fd_ = ::open(timing.c_str(), O_RDWR | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (timing_fd_ < 0) throw OutputError("cannot open " + timing.string() + ": " + std::strerror(errno));
    const std::string ttext = read_fd(timing_fd_);
    std::size_t tcomplete = 0;
    csv_records(ttext, tcomplete);
    if (tcomplete < ttext.size() && ::ftruncate(timing_fd_, static_cast<off_t>(tcomplete)) != 0)
      throw OutputError("cannot write " + timing.string() + ": " + std::strerror(errno));
    if (tcomplete == 0) write_whole(timing_fd_, "task,wall_seconds\n", timing.string());
  } catch (...) {
    if (timing_fd_ >= 0) ::close(timing_fd_);
    ::close(fd_);
    fd_ = timing_fd_ = -1;
    throw;
  }
}

Journal::~Journal() {
  if (timing_fd_ >= 0) ::close(timing_fd_);
  if (fd_ >= 0) ::close(fd_);  // releases the lock
}

void Journal::append(const TaskResult& r) {
  write_whole(fd_, csv_line(r.cells), "a sweep journal");
  done_[r.index] = r.status;
  write_whole(timing_fd_, std::to_string(r.index) + "," + format_number(r.wall_seconds) + "\n", "a sweep timing file");
}

// ---- the merge ------------------------------------------------------------------------------------------

MergeOutcome merge_results(const std::string& dir, Diagnostics& diags) {
  MergeOutcome out;
  const fs::path d(dir);
  const Manifest m = read_manifest(d);
  if (!m.present || !m.readable) {
    diags.add(dir, "", m.present ? "its manifest.json is unreadable" : "not a sweep directory (no manifest.json)");
    return out;
  }
  out.n_tasks = m.n_tasks;
  const std::string header_line = csv_line(m.columns);
  const int status_col = status_column(m.columns);
  const std::regex name_re("shard-([0-9]+)-of-([0-9]+)\\.csv");
  std::vector<fs::path> journals;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(d / "shards", ec))
    if (std::regex_match(e.path().filename().string(), name_re)) journals.push_back(e.path());
  std::sort(journals.begin(), journals.end());

  std::map<std::size_t, std::string> lines;        // task -> its line (canonical CSV)
  std::map<std::size_t, std::string> line_source;  // task -> the journal that gave it
  std::vector<std::string> cells;
  for (const auto& jp : journals) {
    const std::string display = jp.string();
    std::smatch mm;
    const std::string fname = jp.filename().string();
    std::regex_match(fname, mm, name_re);
    Shard shard;
    parse_size(mm[1].str(), shard.index);
    parse_size(mm[2].str(), shard.count);
    bool ok = false;
    const std::string text = read_all(jp, ok);
    if (!ok) {
      diags.add(display, "", "cannot read it");
      continue;
    }
    std::size_t complete = 0;
    const auto records = csv_records(text, complete);
    if (records.size() < 2) continue;  // a journal begun and never written to
    const std::string first = journal_first_line(m.fingerprint, shard);
    if (records[0] != first) {
      diags.add(display, "", "is a journal of another sweep ('" +
                                 std::string(records[0].substr(0, records[0].size() - 1)) + "', this directory's is '" +
                                 first.substr(0, first.size() - 1) + "')");
      continue;
    }
    if (records[1] != header_line) {
      diags.add(display, "", "its header differs from the manifest's columns");
      continue;
    }
    std::map<std::size_t, std::string> own;  // the last line per task wins within a journal
    for (std::size_t r = 2; r < records.size(); ++r) {
      std::size_t task = 0;
      if (!parse_csv_line(records[r], cells) || cells.size() != m.columns.size() || !parse_size(cells[0], task) ||
          task >= m.n_tasks || task % shard.count != shard.index) {
        diags.add(display, "", "line " + std::to_string(r + 1) + " is malformed");
        break;
      }
      own[task] = csv_line(cells);
    }
    for (auto& [task, line] : own) {
      auto it = lines.find(task);
      if (it == lines.end()) {
        lines[task] = line;
        line_source[task] = display;
      } else if (it->second != line) {
        diags.add(display, "", "disagrees with " + line_source[task] + " on task " + std::to_string(task) +
                                   " (shards of different splits mixed: remove one split's journals)");
      }
    }
  }
  if (!diags.ok()) return out;
  out.present = lines.size();
  for (std::size_t i = 0; i < m.n_tasks; ++i)
    if (lines.find(i) == lines.end()) out.missing.push_back(i);
  for (const auto& [task, line] : lines) {
    if (status_col < 0) continue;
    parse_csv_line(line, cells);
    ++out.statuses[cells[static_cast<std::size_t>(status_col)]];
  }
  if (!out.missing.empty()) return out;
  std::string text = header_line;
  for (const auto& [task, line] : lines) text += line;
  write_atomically(d / "results.csv", text);
  out.written = true;
  return out;
}

}  // namespace tentacle::sweep
