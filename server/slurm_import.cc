// slurm_import.cc: job directories and squeue / scontrol output, read back.
#include "server/slurm_import.h"

#include <fstream>
#include <sstream>

#include <spdlog/spdlog.h>

#include "io/csv.h"
#include "io/proto_json.h"

namespace magfilt {
namespace {

std::optional<std::string> slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string trim(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == ' ')) s.pop_back();
  size_t a = 0;
  while (a < s.size() && s[a] == ' ') ++a;
  return s.substr(a);
}

}  // namespace

std::vector<v1::Sample> read_new_samples(TrackedJob& t) {
  std::vector<v1::Sample> out;
  std::ifstream in(t.dir + "/samples.csv", std::ios::binary);
  if (!in) return out;
  in.seekg(std::streamoff(t.offset));
  if (!in) return out;
  std::string chunk((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // only complete lines: magfilt-sim flushes whole rows, but a reader may see a row half
  // written (or a node may die in the middle of one).
  size_t last_nl = chunk.rfind('\n');
  if (last_nl == std::string::npos) return out;
  size_t pos = 0;
  while (pos <= last_nl) {
    size_t nl = chunk.find('\n', pos);
    std::string_view line(chunk.data() + pos, nl - pos);
    pos = nl + 1;
    if (line.empty() || line.rfind("seq,", 0) == 0) continue;  // the header
    v1::Sample s;
    if (!io::csv_parse_row(line, &s)) {
      spdlog::warn("job {}: samples.csv line at byte {} does not parse; skipped", t.id,
                   t.offset + (pos - line.size() - 1));
      continue;
    }
    if (s.seq() <= t.imported_seq) continue;  // already in the store (a re-attach)
    if (s.seq() != t.imported_seq + 1) {
      spdlog::warn("job {}: samples.csv jumps from seq {} to {}", t.id, t.imported_seq, s.seq());
    }
    t.imported_seq = s.seq();
    out.push_back(std::move(s));
  }
  t.offset += last_nl + 1;
  return out;
}

std::vector<SqueueLine> parse_squeue(const std::string& out) {
  std::vector<SqueueLine> lines;
  std::istringstream in(out);
  std::string line;
  while (std::getline(in, line)) {
    line = trim(line);
    if (line.empty()) continue;
    SqueueLine l;
    std::vector<std::string> f;
    std::string cell;
    std::istringstream ls(line);
    while (std::getline(ls, cell, '|')) f.push_back(trim(cell));
    if (f.size() < 2) continue;
    l.slurm_id = f[0];
    l.state = f[1];
    if (f.size() > 2) l.node = f[2];
    if (f.size() > 3) l.reason = f[3];
    lines.push_back(std::move(l));
  }
  return lines;
}

ScontrolJob parse_scontrol(const std::string& out) {
  ScontrolJob j;
  // "Key=Value Key=Value ..." (scontrol -o); values have no spaces except Reason's,
  // which runs to the next " Key=".
  auto field = [&](const std::string& key) -> std::string {
    std::string pat = " " + key + "=";
    std::string text = " " + out;
    size_t a = text.find(pat);
    if (a == std::string::npos) return "";
    a += pat.size();
    size_t b = text.find(' ', a);
    while (b != std::string::npos) {
      size_t eq = text.find('=', b + 1), sp = text.find(' ', b + 1);
      if (eq != std::string::npos && (sp == std::string::npos || eq < sp)) break;
      b = sp;
    }
    return trim(text.substr(a, b == std::string::npos ? std::string::npos : b - a));
  };
  j.state = field("JobState");
  j.reason = field("Reason");
  j.exit_code = field("ExitCode");
  j.node = field("NodeList");
  if (j.node == "(null)") j.node.clear();
  return j;
}

bool slurm_pending(const std::string& s) {
  return s == "PENDING" || s == "CONFIGURING" || s == "REQUEUED" || s == "REQUEUE_HOLD" ||
         s == "REQUEUE_FED" || s == "RESV_DEL_HOLD";
}

bool slurm_running(const std::string& s) {
  return s == "RUNNING" || s == "COMPLETING" || s == "STAGE_OUT" || s == "SIGNALING";
}

std::optional<int> read_exit_status(const std::string& dir) {
  auto t = slurp(dir + "/exit_status");
  if (!t) return std::nullopt;
  try {
    return std::stoi(trim(*t));
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

std::string read_sim_error(const std::string& dir) {
  auto t = slurp(dir + "/sim.err");
  if (!t) return "";
  std::istringstream in(*t);
  std::string line, last;
  while (std::getline(in, line)) {
    if (line.rfind("magfilt-sim:", 0) == 0 && line.find("done:") == std::string::npos) {
      last = trim(line);
    }
  }
  return last;
}

bool read_result(const std::string& dir, v1::Result* result, std::vector<v1::Particle>* particles,
                 std::string* why) {
  auto rj = slurp(dir + "/result.json");
  if (!rj) {
    *why = "no result.json in " + dir;
    return false;
  }
  try {
    io::from_json(*rj, result, "result.json");
  } catch (const std::invalid_argument& e) {
    *why = std::string("result.json does not parse: ") + e.what();
    return false;
  }
  auto pc = slurp(dir + "/particles.csv");
  if (!pc) {
    *why = "no particles.csv in " + dir;
    return false;
  }
  std::istringstream in(*pc);
  std::string line;
  bool header = true;
  while (std::getline(in, line)) {
    if (header) {
      header = false;
      if (line + "\n" != io::particles_csv_header()) {
        *why = "particles.csv has other columns than this magfiltd's (" + line + ")";
        return false;
      }
      continue;
    }
    if (line.empty()) continue;
    v1::Particle p;
    if (!io::csv_parse_row(line, &p)) {
      *why = "particles.csv line " + std::to_string(particles->size() + 2) + " does not parse";
      return false;
    }
    particles->push_back(std::move(p));
  }
  return true;
}

}  // namespace magfilt
