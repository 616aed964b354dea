// speed_accuracy: charts speed against accuracy for the integrators and time steps, on
// the same runs (docs/performance/speed-accuracy.md). three kinds of case:
//   collision (no --scene): head-on Hertz collisions with damping (restitution e = 0.5);
//       accuracy is the relative error of the rebound restitution against the requested e
//       (exact for this contact model, docs/physics.md §4.3). one collision alone is noisy: the
//       error depends on where in a step the contact starts. so every configuration runs 3 impact
//       speeds x 4 start phases (the initial gap shifted by k/4 of the distance closed in one
//       step), and the error is the mean |e - 0.5| / 0.5 over the 12; wall time is the sum over
//       the 12.
//   filtration scene (process on, e.g. scenes/quickstart.json): against a reference run
//       at a 4x smaller dt_safety than the smallest charted: |cake porosity - ref|, the
//       relative error of the Ruth-fit specific cake resistance alpha, of the filtrate
//       volume at t* = half the reference's end time, and of the end time itself.
//   bed scene (NO_FLOW, e.g. scenes/settling-bed.json): |interior porosity - ref| (slab
//       2 d above the medium to 2 d below the bed top, bench/metrics.h) and the relative
//       error of the mean particle height.
// the reference is velocity Verlet; --floor adds BEEMAN at the reference dt and prints its
// deviation from the reference: two accurate integrators differ by this much (DEM packings
// are chaotic, so errors below this floor are not resolved).
// every configuration runs --reps times, alternating configurations within each round
// (noisy machines: compare within one run); the wall time is the median. the accuracy is
// checked to be identical in every repetition (the core is deterministic).
// --drag-updates WITH_FORCES,EXACT adds the drag update (numerics.drag_update, docs/physics.md
// §5.4) as a configuration axis (EXACT with velocity Verlet only); --floor-with EXACT takes
// the floor from velocity Verlet with the exact drag update at the reference's dt instead of
// BEEMAN (whose drag limit makes fine-particle references costly).
// usage: magfilt-bench-speed-accuracy [--scene FILE] [--set PATH=VALUE ...] [--reps N]
//          [--safety a,b,...] [--integrators VELOCITY_VERLET,ABM3,BEEMAN,EULER]
//          [--drag-updates WITH_FORCES,EXACT] [--floor] [--floor-with BEEMAN|EXACT] [--csv F]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <time.h>

#include <CLI/CLI.hpp>

#include "bench/metrics.h"
#include "core/api.h"
#include "io/scene_json.h"

namespace {

using magfilt::v1::Scene;
namespace mb = magfilt::bench;

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string x; std::getline(ss, x, ',');)
    if (!x.empty()) out.push_back(x);
  return out;
}

std::string load_avg() {
  std::ifstream f("/proc/loadavg");
  std::string s;
  std::getline(f, s);
  return s + "\n";
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n == 0 ? NAN : n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// one head-on collision along z: beads of 10 um at speed v each, gap closed at t ~ 2e-5 s.
std::string collision_json(double v, double gap) {
  const double a = 5e-6, zc = 5e-5, h = a + 0.5 * gap;
  char buf[1200];
  std::snprintf(buf, sizeof buf, R"({
  "name": "bench: head-on Hertz collision, e = 0.5",
  "domain": {"lx_m": 1e-4, "ly_m": 1e-4, "liquid_height_m": 1e-4, "gravity_off": true},
  "fluid": {"no_drag": true},
  "particles": {"density_kg_m3": 1500, "diameter_m": 1e-5, "explicit": [
    {"x_m": 5e-5, "y_m": 5e-5, "z_m": %.17g, "vz_m_per_s": %.17g},
    {"x_m": 5e-5, "y_m": 5e-5, "z_m": %.17g, "vz_m_per_s": %.17g}]},
  "contact": {"stiffness_model": "HERTZ_MATERIAL", "youngs_modulus_pa": 1e8, "poisson_ratio": 0.3, "restitution": 0.5},
  "process": {"mode": "NO_FLOW"},
  "stop": {"end_time_s": 6e-5}
})",
                zc - h, v, zc + h, -v);
  return buf;
}

constexpr double kRestitution = 0.5;
constexpr double kSpeeds[] = {0.02, 0.05, 0.1};
constexpr int kPhases = 4;

struct Config {
  std::string integrator;
  double safety;
  std::string drag = "WITH_FORCES";
  double dt = 0;  // a fixed dt instead of the safety factor (0: derived)
};

void apply(Scene& sc, const std::string& integrator, double safety,
           const std::string& drag = "WITH_FORCES", double dt = 0) {
  magfilt::v1::Integrator kind;
  magfilt::v1::Integrator_Parse(integrator, &kind);
  sc.mutable_numerics()->set_integrator(kind);
  sc.mutable_numerics()->set_dt_safety(safety);
  magfilt::v1::DragUpdate update;
  magfilt::v1::DragUpdate_Parse(drag, &update);
  sc.mutable_numerics()->set_drag_update(update);
  if (dt > 0) sc.mutable_numerics()->set_dt_s(dt);
}

struct Measured {
  double wall = 0, cpu = 0, steps = 0, pps = 0, dt = 0;
  bool failed = false;
  std::map<std::string, double> metric;  // accuracy figures of this run
};

struct Reference {
  magfilt::RunOutcome out;
  std::vector<std::pair<double, double>> tv;
  double t_star = 0, v_star = 0, eps_int = 0, zmean = 0;
};

Reference reference_from(const magfilt::RunOutcome& out, std::vector<std::pair<double, double>> tv,
                         double area) {
  Reference r{out, std::move(tv)};
  r.t_star = 0.5 * out.result.t_end_s();
  r.v_star = mb::volume_at(r.tv, r.t_star);
  r.eps_int = mb::interior_porosity(out.particles, area);
  r.zmean = mb::mean_height(out.particles);
  return r;
}

// accuracy figures of one scene run against the reference
std::map<std::string, double> scene_metrics(const magfilt::RunOutcome& o,
                                            const std::vector<std::pair<double, double>>& tv,
                                            const Reference& ref, bool flow, double area) {
  std::map<std::string, double> m;
  if (flow) {
    m["porosity_abs_err"] = std::abs(o.result.cake_porosity() - ref.out.result.cake_porosity());
    m["alpha_rel_err"] =
        mb::rel_err(o.result.alpha_fit_m_per_kg(), ref.out.result.alpha_fit_m_per_kg());
    m["V_at_tstar_rel_err"] = mb::rel_err(mb::volume_at(tv, ref.t_star), ref.v_star);
    m["t_end_rel_err"] = mb::rel_err(o.result.t_end_s(), ref.out.result.t_end_s());
  } else {
    m["interior_porosity_abs_err"] =
        std::abs(mb::interior_porosity(o.particles, area) - ref.eps_int);
    m["mean_height_rel_err"] = mb::rel_err(mb::mean_height(o.particles), ref.zmean);
  }
  return m;
}

using Clock = std::chrono::steady_clock;

// cpu time of this process [s]: on a loaded machine the wall time also counts the time the
// run waited for a core; the cpu time does not (both are reported).
double cpu_now() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

Measured run_scene_case(const Scene& base, const Config& c, const Reference& ref, bool flow,
                        double area) {
  Scene sc = base;
  apply(sc, c.integrator, c.safety, c.drag, c.dt);
  mb::SeriesSink sink;
  const auto t0 = Clock::now();
  const double c0 = cpu_now();
  const magfilt::RunOutcome out = magfilt::run_scene(sc, sink);
  Measured m;
  m.cpu = cpu_now() - c0;
  m.wall = std::chrono::duration<double>(Clock::now() - t0).count();
  m.steps = static_cast<double>(out.result.steps());
  m.dt = out.result.dt_s();
  m.pps = m.cpu > 0 ? out.result.particles() * m.steps / m.cpu : 0;
  m.failed = out.status != magfilt::RunOutcome::Status::kSucceeded;
  if (!m.failed) m.metric = scene_metrics(out, sink.tv, ref, flow, area);
  return m;
}

// the step of a configuration at impact speed v (a one-step probe run)
double probe_dt(const Config& c, double v) {
  Scene sc = magfilt::io::scene_from_json(collision_json(v, 4e-5 * v));
  apply(sc, c.integrator, c.safety);
  sc.mutable_stop()->set_max_steps(1);
  mb::SeriesSink sink;
  return magfilt::run_scene(sc, sink).result.dt_s();
}

// 3 speeds x 4 start phases; the phase shifts the gap by k/4 of 2 v dt
Measured run_collision_case(const Config& c, const std::vector<double>& dts) {
  Measured m;
  double sum = 0, mx = 0, bias = 0;
  int n = 0;
  for (size_t s = 0; s < std::size(kSpeeds); ++s) {
    const double v = kSpeeds[s];
    for (int k = 0; k < kPhases; ++k) {
      const double gap = 4e-5 * v + (static_cast<double>(k) / kPhases) * 2 * v * dts[s];
      Scene sc = magfilt::io::scene_from_json(collision_json(v, gap));
      apply(sc, c.integrator, c.safety);
      mb::SeriesSink sink;
      const auto t0 = Clock::now();
      const double c0 = cpu_now();
      const magfilt::RunOutcome out = magfilt::run_scene(sc, sink);
      m.cpu += cpu_now() - c0;
      m.wall += std::chrono::duration<double>(Clock::now() - t0).count();
      m.steps += static_cast<double>(out.result.steps());
      m.dt = out.result.dt_s();
      if (out.status != magfilt::RunOutcome::Status::kSucceeded || out.particles.size() != 2) {
        m.failed = true;
        continue;
      }
      // separating speed over approach speed (2 v)
      const double e = (out.particles[1].vz_m_per_s() - out.particles[0].vz_m_per_s()) / (2 * v);
      const double err = (e - kRestitution) / kRestitution;
      sum += std::abs(err);
      mx = std::max(mx, std::abs(err));
      bias += err;
      ++n;
    }
  }
  m.steps /= static_cast<double>(std::size(kSpeeds) * kPhases);  // mean steps per collision
  m.pps = m.cpu > 0 ? 2 * m.steps * std::size(kSpeeds) * kPhases / m.cpu : 0;
  if (!m.failed) {
    m.metric["e_rel_err_mean"] = sum / n;
    m.metric["e_rel_err_max"] = mx;
    m.metric["e_rel_err_bias"] = bias / n;
  }
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"magfilt speed vs accuracy benchmark"};
  std::string scene_file, safety_s = "0.05,0.1,0.2,0.4,0.8",
                          integ_s = "VELOCITY_VERLET,ABM3,BEEMAN,EULER", csv,
                          drag_s = "WITH_FORCES", floor_with = "BEEMAN";
  std::vector<std::string> sets;
  int reps = 3;
  bool floor = false;
  double ref_safety = 0;
  app.add_option("--scene", scene_file, "scene file (default: built-in head-on collisions)");
  app.add_option("--set", sets, "override a scene field: PATH=VALUE (repeatable)");
  app.add_option("--reps", reps, "repetitions per configuration (alternating)");
  app.add_option("--safety", safety_s, "numerics.dt_safety values (fraction of the stable dt)");
  app.add_option("--integrators", integ_s, "integrators (proto enum names)");
  app.add_option("--ref-safety", ref_safety,
                 "dt_safety of the reference run (default: smallest / 4)");
  app.add_flag("--floor", floor,
               "also run BEEMAN at the reference dt: the chaos floor of the errors");
  app.add_option("--drag-updates", drag_s,
                 "numerics.drag_update values (EXACT: velocity Verlet only)");
  app.add_option("--floor-with", floor_with,
                 "BEEMAN, or EXACT: velocity Verlet with the exact drag at the reference dt");
  app.add_option("--csv", csv, "also write the table as CSV");
  CLI11_PARSE(app, argc, argv);
  const std::string load_start = load_avg();

  const bool collision = scene_file.empty();
  Scene base;
  try {
    if (!collision) base = magfilt::io::load_scene_file(scene_file, sets);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench: %s\n", e.what());
    return 2;
  }
  std::vector<Config> configs;
  for (const auto& d : split(drag_s))
    for (const auto& i : split(integ_s))
      if (d != "EXACT" || i == "VELOCITY_VERLET")
        for (const auto& s : split(safety_s)) configs.push_back({i, std::stod(s), d});
  const double area = base.domain().lx_m() * base.domain().ly_m();
  const bool flow = !collision && base.process().mode() != magfilt::v1::NO_FLOW;

  // reference for scene runs: velocity verlet at a quarter of the smallest safety factor
  Reference ref;
  std::map<std::string, double> floor_metric;
  if (!collision) {
    double smin = 1;
    for (const auto& c : configs) smin = std::min(smin, c.safety);
    if (ref_safety <= 0) ref_safety = smin / 4;
    Scene sc = base;
    apply(sc, "VELOCITY_VERLET", ref_safety);
    mb::SeriesSink sink;
    const auto out = magfilt::run_scene(sc, sink);
    if (out.status != magfilt::RunOutcome::Status::kSucceeded) {
      std::fprintf(stderr, "bench: reference run failed: %s\n", out.error.c_str());
      return 1;
    }
    ref = reference_from(out, sink.tv, area);
    if (floor) {
      const Config fc = floor_with == "EXACT"
                            ? Config{"VELOCITY_VERLET", ref_safety, "EXACT", out.result.dt_s()}
                            : Config{"BEEMAN", ref_safety};
      const Measured f = run_scene_case(base, fc, ref, flow, area);
      floor_metric = f.metric;
    }
  }
  std::vector<std::vector<double>> dts(configs.size());
  if (collision)
    for (size_t k = 0; k < configs.size(); ++k)
      for (double v : kSpeeds) dts[k].push_back(probe_dt(configs[k], v));

  std::vector<std::vector<Measured>> runs(configs.size());
  for (int r = 0; r < reps; ++r)
    for (size_t k = 0; k < configs.size(); ++k)
      runs[k].push_back(collision ? run_collision_case(configs[k], dts[k])
                                  : run_scene_case(base, configs[k], ref, flow, area));

  std::printf(
      "# speed vs accuracy: %s\n",
      collision ? "head-on Hertz collisions (e = 0.5), 3 speeds x 4 phases" : scene_file.c_str());
  std::printf("# command:");
  for (int i = 0; i < argc; ++i) std::printf(" %s", argv[i]);
  std::printf(
      "\n# %d alternating repetitions per configuration; wall and cpu time are medians (min-max);\n"
      "# particle-steps/s per cpu second (median); load avg at start %s",
      reps, load_start.c_str());
  std::vector<std::string> names;
  for (const auto& rk : runs)
    if (!rk.back().failed) {
      for (const auto& [k, v] : rk.back().metric) names.push_back(k);
      break;
    }
  std::printf(
      "| integrator | drag update | dt_safety | dt s | steps | wall s (min-max) | cpu s (min-max) "
      "| "
      "particle-steps/cpu-s |");
  for (const auto& n : names) std::printf(" %s |", n.c_str());
  std::printf("\n|---|---|---|---|---|---|---|---|");
  for (size_t k = 0; k < names.size(); ++k) std::printf("---|");
  std::printf("\n");
  std::ofstream out_csv;
  if (!csv.empty()) {
    out_csv.open(csv);
    out_csv << "integrator,drag_update,dt_safety,dt_s,steps,wall_s_median,wall_s_min,wall_s_max,"
               "cpu_s_median,"
               "cpu_s_min,cpu_s_max,"
               "particle_steps_per_cpu_s";
    for (const auto& n : names) out_csv << "," << n;
    out_csv << "\n";
  }
  for (size_t k = 0; k < configs.size(); ++k) {
    std::vector<double> walls, cpus, pps;
    bool same = true;
    for (const auto& m : runs[k]) {
      walls.push_back(m.wall);
      cpus.push_back(m.cpu);
      pps.push_back(m.pps);
      same = same && m.metric == runs[k].front().metric;
    }
    const Measured& last = runs[k].back();
    const double w = median(walls);
    const double wmin = *std::min_element(walls.begin(), walls.end());
    const double wmax = *std::max_element(walls.begin(), walls.end());
    const double c = median(cpus);
    const double cmin = *std::min_element(cpus.begin(), cpus.end());
    const double cmax = *std::max_element(cpus.begin(), cpus.end());
    std::printf("| %s | %s | %g | %.3g | %.0f | %.3g (%.3g-%.3g) | %.3g (%.3g-%.3g) | %.3g |",
                configs[k].integrator.c_str(), configs[k].drag.c_str(), configs[k].safety, last.dt,
                last.steps, w, wmin, wmax, c, cmin, cmax, median(pps));
    if (out_csv)
      out_csv << configs[k].integrator << "," << configs[k].drag << "," << configs[k].safety << ","
              << last.dt << "," << last.steps << "," << w << "," << wmin << "," << wmax << "," << c
              << "," << cmin << "," << cmax << "," << median(pps);
    for (const auto& n : names) {
      const auto it = last.metric.find(n);
      const double v = (last.failed || it == last.metric.end()) ? NAN : it->second;
      if (std::isnan(v))
        std::printf(" FAILED |");
      else
        std::printf(" %.3g |", v);
      if (out_csv) out_csv << "," << v;
    }
    std::printf("%s\n", same ? "" : " (accuracy differed between repetitions!)");
    if (out_csv) out_csv << "\n";
  }
  std::printf("# load avg at end %s", load_avg().c_str());
  if (!collision) {
    const auto& rr = ref.out.result;
    std::printf(
        "# reference: VELOCITY_VERLET at dt_safety %g (dt %.3g s, %lld steps, %.3g s wall): ",
        ref_safety, rr.dt_s(), static_cast<long long>(rr.steps()), rr.wall_time_s());
    if (flow)
      std::printf("cake porosity %.5f, alpha %.5g m/kg, V(t* = %.4g s) %.5g m3, t_end %.5g s\n",
                  rr.cake_porosity(), rr.alpha_fit_m_per_kg(), ref.t_star, ref.v_star,
                  rr.t_end_s());
    else
      std::printf("interior porosity %.5f, mean height %.5g m\n", ref.eps_int, ref.zmean);
    if (floor) {
      std::printf("# floor: %s deviates from the reference by",
                  floor_with == "EXACT"
                      ? "VELOCITY_VERLET with the exact drag update at the reference dt"
                      : "BEEMAN at the reference dt_safety");
      for (const auto& [k, v] : floor_metric) std::printf(" %s %.3g", k.c_str(), v);
      std::printf("\n");
    }
  }
  return 0;
}
